<?xml version="1.0" encoding="UTF-8"?>
<!-- AppStream metadata for software centres; installed as /usr/share/metainfo/org.isolab.Isolab.metainfo.xml.
     The build fills in the version and date and validates the result with appstreamcli when present. -->
<component type="desktop-application">
  <id>org.isolab.Isolab</id>
  <metadata_license>CC0-1.0</metadata_license>
  <name>Isolab</name>
  <summary>Medical volume viewer with exact patient geometry and isosurfaces</summary>
  <description>
    <p>
      Isolab opens CT and MR volumes (DICOM series, NIfTI, NRRD and MetaImage), keeps their
      patient geometry exact (anisotropic spacing, gantry tilt, uneven slice positions) and shows them
      as axial, coronal and sagittal slices in true proportions and as an isosurface extracted by
      marching cubes.
    </p>
    <p>Features:</p>
    <ul>
      <li>A geometry report for every load: spacing, gaps, tilt and warnings</li>
      <li>Slice browsing with window and level</li>
      <li>Isosurfaces in patient millimetres, exported as PLY, STL or OBJ</li>
      <li>isolab-cli, a headless command line with the same algorithms and JSON output</li>
      <li>isolab-synth, phantoms with analytic truth for testing and teaching</li>
      <li>Plugins that add algorithms to the application and the command line alike</li>
    </ul>
  </description>
  <launchable type="desktop-id">isolab.desktop</launchable>
  <categories>
    <category>Science</category>
    <category>MedicalSoftware</category>
  </categories>
  <keywords>
    <keyword>DICOM</keyword>
    <keyword>NIfTI</keyword>
    <keyword>CT</keyword>
    <keyword>MRI</keyword>
    <keyword>isosurface</keyword>
  </keywords>
  <provides>
    <binary>isolab</binary>
    <binary>isolab-cli</binary>
    <binary>isolab-synth</binary>
    <mediatype>application/x-nifti</mediatype>
    <mediatype>application/x-nifti-gz</mediatype>
    <mediatype>application/x-nrrd</mediatype>
    <mediatype>application/x-metaimage</mediatype>
    <mediatype>application/dicom</mediatype>
  </provides>
  <requires>
    <display_length compare="ge">768</display_length>
  </requires>
  <supports>
    <control>pointing</control>
    <control>keyboard</control>
  </supports>
  <content_rating type="oars-1.1"/>
  <releases>
    <release version="@PROJECT_VERSION@" date="@ISOLAB_RELEASE_DATE@">
      <description>
        <p>First packaged release: the viewer, isolab-cli and isolab-synth.</p>
      </description>
    </release>
  </releases>
</component>
