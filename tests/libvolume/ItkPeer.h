#pragma once
// ITK as a peer reader in the tests: the LPS position ITK gives a voxel of a file, through
// itk::ImageFileReader with the named ImageIO (no factories), for comparison with readVolume.
#include <itkImage.h>
#include <itkImageFileReader.h>
#include <itkMetaImageIO.h>
#include <itkNiftiImageIO.h>
#include <itkNrrdImageIO.h>

#include <filesystem>
#include <string>

#include "isolab/geom/Math.h"

namespace isolab::test {

/// itk::Image<float, 3> header of a file read by ITK (throws itk::ExceptionObject on failure).
inline itk::Image<float, 3>::Pointer itkHeader(const std::filesystem::path& path, const std::string& io) {
    using Image = itk::Image<float, 3>;
    auto reader = itk::ImageFileReader<Image>::New();
    if (io == "nifti") reader->SetImageIO(itk::NiftiImageIO::New());
    else if (io == "nrrd") reader->SetImageIO(itk::NrrdImageIO::New());
    else reader->SetImageIO(itk::MetaImageIO::New());
    reader->SetFileName(path.string());
    reader->UpdateOutputInformation();
    Image::Pointer image = reader->GetOutput();
    image->DisconnectPipeline();
    return image;
}

/// ITK's physical (LPS mm) position of voxel (i, j, k).
inline geom::Vec3d itkPatientFromVoxel(const itk::Image<float, 3>* image, double i, double j, double k) {
    itk::ContinuousIndex<double, 3> index;
    index[0] = i, index[1] = j, index[2] = k;
    itk::Point<double, 3> p;
    image->TransformContinuousIndexToPhysicalPoint(index, p);
    return {p[0], p[1], p[2]};
}

}  // namespace isolab::test
