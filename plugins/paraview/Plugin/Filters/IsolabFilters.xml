<ServerManagerConfiguration>
  <ProxyGroup name="sources">
    <SourceProxy name="IsolabVolumeReader" class="vtkIsolabVolumeReader" label="Isolab Volume Reader">
      <Documentation short_help="Isolab's geometry-faithful DICOM/NIfTI/NRRD/MetaImage reader (LPS mm).">
        Reads a volume with Isolab's libvolume: spacing, origin and direction as read (LPS mm); the
        geometry report lines in the field data IsolabGeometryReport. Sub-extents are read out of core
        from uncompressed NIfTI, NRRD and MetaImage files.
      </Documentation>
      <StringVectorProperty name="FileName" command="SetFileName" number_of_elements="1" animateable="0" panel_visibility="never">
        <FileListDomain name="files"/>
        <Documentation>The volume file, or a DICOM series' file or folder.</Documentation>
      </StringVectorProperty>
      <StringVectorProperty name="SeriesUid" command="SetSeriesUid" number_of_elements="1" default_values="">
        <Documentation>DICOM folders: the SeriesInstanceUID (empty: the series with most slices).</Documentation>
      </StringVectorProperty>
      <Hints>
        <ReaderFactory extensions="nii nii.gz hdr img nrrd nhdr mha mhd dcm" file_description="Isolab volume (geometry-faithful)"/>
      </Hints>
    </SourceProxy>
  </ProxyGroup>
  <ProxyGroup name="filters">
    <SourceProxy name="IsolabIsosurface" class="vtkIsolabIsosurface" label="Isolab Isosurface">
      <Documentation short_help="Isolab's MC33 isosurface, piece by piece, pieces meeting exactly.">
        The MC33 isosurface of the input's scalars. Under MPI each rank extracts its z-slab of cube
        layers from its ghosted extent; Isolab Merge Pieces welds the pieces into the one-process mesh.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups"><Group name="sources"/><Group name="filters"/></ProxyGroupDomain>
        <DataTypeDomain name="input_type"><DataType value="vtkImageData"/></DataTypeDomain>
      </InputProperty>
      <DoubleVectorProperty name="Level" command="SetLevel" number_of_elements="1" default_values="0">
        <Documentation>The iso value, in the scalars' units (HU for CT).</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="ComputeNormals" command="SetComputeNormals" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
      </IntVectorProperty>
      <IntVectorProperty name="Threads" command="SetThreads" number_of_elements="1" default_values="0">
        <IntRangeDomain name="range" min="0"/>
        <Documentation>Threads per rank (0: all cores).</Documentation>
      </IntVectorProperty>
      <Hints><ShowInMenu category="Isolab"/></Hints>
    </SourceProxy>
    <SourceProxy name="IsolabMergePieces" class="vtkIsolabMergePieces" label="Isolab Merge Pieces">
      <Documentation short_help="Welds every rank's isosurface piece on rank 0 (global edge keys).">
        Gathers the pieces of Isolab Isosurface on rank 0 and welds them by their global edge keys:
        the mesh one process makes. Other ranks hold an empty mesh.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups"><Group name="sources"/><Group name="filters"/></ProxyGroupDomain>
        <DataTypeDomain name="input_type"><DataType value="vtkPolyData"/></DataTypeDomain>
      </InputProperty>
      <Hints><ShowInMenu category="Isolab"/></Hints>
    </SourceProxy>
    <SourceProxy name="IsolabMeshReport" class="vtkIsolabMeshReport" label="Isolab Mesh Report">
      <Documentation short_help="Watertight, manifold, area and volume of a triangle mesh, as a table.">
        One row: triangles, vertices, watertight, manifold, boundary and non-manifold edges,
        components, Euler characteristic, area_mm2, volume_mm3.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups"><Group name="sources"/><Group name="filters"/></ProxyGroupDomain>
        <DataTypeDomain name="input_type"><DataType value="vtkPolyData"/></DataTypeDomain>
      </InputProperty>
      <Hints><ShowInMenu category="Isolab"/><View type="SpreadSheetView"/></Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
