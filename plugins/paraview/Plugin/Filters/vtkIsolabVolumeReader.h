#pragma once
/// @file vtkIsolabVolumeReader.h
/// @brief Isolab's geometry-faithful volume reader (libvolume's VolumeIO) as a ParaView reader:
/// DICOM series (a file or the folder of the series), NIfTI, NRRD and MetaImage, as vtkImageData in
/// LPS mm with the spacing, origin and direction Isolab read (DESIGN.md, Coordinates and geometry).
/// The geometry report's lines are the string field data `IsolabGeometryReport`; uneven or tilted
/// slices keep their exact positions in `IsolabSlicePositions` (IsolabVtkConvert.h).
///
/// Sub-extents are produced (ParaView's pieces and ghost levels, the isosurface's z-slabs):
/// uncompressed NIfTI, NRRD raw and MetaImage raw files are read slab by slab, out of core; DICOM and
/// compressed files are read whole once per process and the requested extent copied out.

#include <memory>
#include <string>

#include <vtkImageAlgorithm.h>

#include "IsolabParaViewFiltersModule.h"

class ISOLABPARAVIEWFILTERS_EXPORT vtkIsolabVolumeReader : public vtkImageAlgorithm {
public:
    static vtkIsolabVolumeReader* New();
    vtkTypeMacro(vtkIsolabVolumeReader, vtkImageAlgorithm);
    void PrintSelf(ostream& os, vtkIndent indent) override;

    vtkSetStdStringFromCharMacro(FileName);
    vtkGetCharFromStdStringMacro(FileName);
    /// DICOM folders: the SeriesInstanceUID to read (empty: the series with most slices).
    vtkSetStdStringFromCharMacro(SeriesUid);
    vtkGetCharFromStdStringMacro(SeriesUid);

    /// 1 when the file looks like a volume Isolab reads (by extension, or a folder).
    int CanReadFile(const char* name);

protected:
    vtkIsolabVolumeReader();
    ~vtkIsolabVolumeReader() override;
    int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
    int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

private:
    vtkIsolabVolumeReader(const vtkIsolabVolumeReader&) = delete;
    void operator=(const vtkIsolabVolumeReader&) = delete;
    struct Source;
    std::string FileName;
    std::string SeriesUid;
    std::unique_ptr<Source> Opened;
};
