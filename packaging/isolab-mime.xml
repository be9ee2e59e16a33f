<?xml version="1.0" encoding="UTF-8"?>
<!-- MIME types of the volume formats Isolab opens that shared-mime-info does not define itself.
     DICOM (application/dicom: *.dcm, DICOMDIR, "DICM" at byte 128) is already in freedesktop.org.xml
     and is not redefined here. Installed as /usr/share/mime/packages/isolab.xml; the shared-mime-info
     trigger rebuilds the MIME cache on install and removal. -->
<mime-info xmlns="http://www.freedesktop.org/standards/shared-mime-info">
  <mime-type type="application/x-nifti">
    <comment>NIfTI image</comment>
    <acronym>NIfTI</acronym>
    <expanded-acronym>Neuroimaging Informatics Technology Initiative</expanded-acronym>
    <generic-icon name="image-x-generic"/>
    <glob pattern="*.nii"/>
    <!-- NIfTI-1 single file: magic "n+1\0" at byte 344; NIfTI-2: "n+2\0" at byte 4 -->
    <magic priority="60">
      <match type="string" value="n+1\0" offset="344"/>
      <match type="string" value="n+2\0" offset="4"/>
    </magic>
  </mime-type>
  <mime-type type="application/x-nifti-gz">
    <comment>NIfTI image (gzip-compressed)</comment>
    <acronym>NIfTI</acronym>
    <expanded-acronym>Neuroimaging Informatics Technology Initiative</expanded-acronym>
    <generic-icon name="image-x-generic"/>
    <sub-class-of type="application/gzip"/>
    <glob pattern="*.nii.gz"/>
  </mime-type>
  <mime-type type="application/x-nrrd">
    <comment>NRRD image</comment>
    <acronym>NRRD</acronym>
    <expanded-acronym>Nearly Raw Raster Data</expanded-acronym>
    <generic-icon name="image-x-generic"/>
    <glob pattern="*.nrrd"/>
    <glob pattern="*.nhdr"/>
    <magic priority="60">
      <match type="string" value="NRRD000" offset="0"/>
    </magic>
  </mime-type>
  <mime-type type="application/x-metaimage">
    <comment>MetaImage image</comment>
    <generic-icon name="image-x-generic"/>
    <glob pattern="*.mha"/>
    <glob pattern="*.mhd"/>
    <magic priority="50">
      <match type="string" value="ObjectType = Image" offset="0:256"/>
      <match type="string" value="NDims = " offset="0"/>
    </magic>
  </mime-type>
</mime-info>
