// bench_dvr: direct volume rendering frame rate. A 512 x 512 x 400 int16 CT (data-synth's ct-torso,
// 0.7 x 0.7 x 1 mm) with the CT-bone preset, rendered while the camera turns 3 degrees a frame:
//   isolab  Isolab's 3-D view (SurfaceView in a shown window: its VolumeRendering, the isosurface
//           renderer's props, the orientation marker and the overlay layer, all it draws)
//   vtk     the same vtkSmartVolumeMapper, transfer functions, sample distance, user matrix and
//           camera in a plain vtkRenderWindow of the same size
// alternating runs in one process; prints JSON: the median frames per second of each, the ratio
// isolab / vtk, which path vtkSmartVolumeMapper took (GPU ray cast or CPU ray cast), and the
// view's rate while the camera moves (interactive quality: vtkSmartVolumeMapper's interactive
// sample-distance adjustment at the interactor's 15/s, and 4 × the sample distance).
// Run under Xvfb:  xvfb-run -a -s "-screen 0 1600x1000x24" build/release/bin/bench_dvr
//
//   bench_dvr [--runs N] [--frames N] [--size W H] [--dims X Y Z]

#include <QApplication>
#include <QSurfaceFormat>

#include <QVTKOpenGLNativeWidget.h>
#include <vtkCamera.h>
#include <vtkColorTransferFunction.h>
#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkMatrix4x4.h>
#include <vtkNew.h>
#include <vtkOpenGLRenderWindow.h>
#include <vtkPiecewiseFunction.h>
#include <vtkPointData.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkRendererCollection.h>
#include <vtkSmartVolumeMapper.h>
#include <vtkVolume.h>
#include <vtkVolumeProperty.h>

#include <algorithm>
#include <chrono>
#include <functional>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "BenchTiming.h"
#include "core/VolumeRenderingSettings.h"
#include "isolab/synth/Phantom.h"
#include "views/SurfaceView.h"
#include "vtk/VtkVolumeAdaptor.h"

using namespace isolab;
using Clock = std::chrono::steady_clock;

namespace {

const char* modeName(int mode) {
    switch (mode) {
    case vtkSmartVolumeMapper::GPURenderMode: return "GPU ray cast";
    case vtkSmartVolumeMapper::RayCastRenderMode: return "CPU ray cast";
    default: return "other";
    }
}

/// Frames per second of @p frames renders, the camera turning 3 degrees about the view-up each.
double framesPerSecond(vtkRenderWindow* window, vtkCamera* camera, int frames, const std::function<void()>& render) {
    const auto t0 = Clock::now();
    for (int f = 0; f < frames; ++f) {
        camera->Azimuth(3);
        render();
        if (auto* gl = vtkOpenGLRenderWindow::SafeDownCast(window)) gl->WaitForCompletion();
    }
    const double seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    return frames / seconds;
}

}  // namespace

int main(int argc, char** argv) {
    int runs = 5, frames = 6, width = 800, height = 600;
    volume::Dims dims{512, 512, 400};
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--runs" && i + 1 < argc) runs = std::max(1, std::atoi(argv[++i]));
        else if (a == "--frames" && i + 1 < argc) frames = std::max(1, std::atoi(argv[++i]));
        else if (a == "--size" && i + 2 < argc) width = std::atoi(argv[++i]), height = std::atoi(argv[++i]);
        else if (a == "--dims" && i + 3 < argc) {
            for (auto& d : dims) d = std::atoi(argv[++i]);
        } else {
            std::fprintf(stderr, "usage: bench_dvr [--runs N] [--frames N] [--size W H] [--dims X Y Z]\n");
            return 2;
        }
    }
    QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
    QApplication::setAttribute(Qt::AA_ShareOpenGLContexts);
    QApplication app(argc, argv);

    const auto t0 = Clock::now();
    auto phantom = synth::ctTorso({.dims = dims, .spacingMm = {0.7, 0.7, 1.0}});
    if (!phantom) {
        std::fprintf(stderr, "bench_dvr: %s\n", phantom.errorText().c_str());
        return 3;
    }
    const auto volume = std::make_shared<const volume::Volume>(std::move(phantom->volume));
    std::fprintf(stderr, "bench_dvr: ct-torso %lldx%lldx%lld int16 made in %.1f s\n", static_cast<long long>(dims[0]),
                 static_cast<long long>(dims[1]), static_cast<long long>(dims[2]), std::chrono::duration<double>(Clock::now() - t0).count());
    app::VolumeRenderingSettings settings = *app::volumeRenderingPreset("CT bone", -1000, 2000);
    settings.enabled = true;
    // Full quality every frame, as the plain mapper (Azimuth() fires no interaction events);
    // setVolumeInteracting() below measures the interactive quality.
    settings.interactiveQuality = true;

    // Isolab's 3-D view.
    app::SurfaceView view;
    view.resize(width, height);
    view.show();
    QApplication::processEvents();
    if (auto ok = view.setRenderedVolume(volume); !ok) {
        std::fprintf(stderr, "bench_dvr: %s\n", ok.errorText().c_str());
        return 3;
    }
    view.setVolumeRendering(settings);
    view.resetCamera();
    auto* widget = static_cast<QVTKOpenGLNativeWidget*>(view.renderWidget());
    vtkRenderWindow* isolabWindow = widget->renderWindow();
    vtkCamera* isolabCamera = isolabWindow->GetRenderers()->GetFirstRenderer()->GetActiveCamera();
    const auto status = view.volumeRenderingStatus();
    const int isolabPixels[2] = {isolabWindow->GetSize()[0], isolabWindow->GetSize()[1]};

    // Plain VTK: the same mapper and functions, same voxels (no copy), same matrix, size and camera.
    auto image = app::vtkImageFromVolume(volume);
    vtkNew<vtkRenderWindow> plainWindow;
    plainWindow->SetSize(isolabPixels[0], isolabPixels[1]);
    vtkNew<vtkRenderer> renderer;
    renderer->GradientBackgroundOn();
    renderer->SetBackground(0.08, 0.09, 0.12);
    renderer->SetBackground2(0.30, 0.32, 0.38);
    plainWindow->AddRenderer(renderer);
    vtkNew<vtkColorTransferFunction> colour;
    vtkNew<vtkPiecewiseFunction> opacity;
    for (const auto& p : settings.points) {
        colour->AddRGBPoint(p.value, p.colour[0], p.colour[1], p.colour[2]);
        opacity->AddPoint(p.value, p.opacity);
    }
    vtkNew<vtkVolumeProperty> property;
    property->SetColor(colour);
    property->SetScalarOpacity(opacity);
    property->SetInterpolationTypeToLinear();
    property->SetShade(settings.shading);
    property->SetAmbient(settings.ambient);
    property->SetDiffuse(settings.diffuse);
    property->SetSpecular(settings.specular);
    property->SetSpecularPower(settings.specularPower);
    vtkNew<vtkSmartVolumeMapper> mapper;
    mapper->SetInputData(image->image);
    mapper->InteractiveAdjustSampleDistancesOff();
    mapper->AutoAdjustSampleDistancesOff();
    mapper->SetSampleDistance(static_cast<float>(status.sampleDistanceMm));
    mapper->SetBlendModeToComposite();
    vtkNew<vtkVolume> prop;
    prop->SetMapper(mapper);
    prop->SetProperty(property);
    prop->SetUserMatrix(image->patientFromImage);
    renderer->AddVolume(prop);
    renderer->GetActiveCamera()->DeepCopy(isolabCamera);
    renderer->ResetCameraClippingRange();

    // Warm-up: the texture uploads and shader builds of both.
    view.render();
    plainWindow->Render();
    std::vector<double> isolabFps, vtkFps;
    for (int r = 0; r < runs; ++r) {
        isolabFps.push_back(framesPerSecond(isolabWindow, isolabCamera, frames, [&] { view.render(); }));
        vtkFps.push_back(framesPerSecond(plainWindow, renderer->GetActiveCamera(), frames, [&] { plainWindow->Render(); }));
        std::fprintf(stderr, "bench_dvr: run %d: isolab %.2f fps, vtk %.2f fps\n", r + 1, isolabFps.back(), vtkFps.back());
    }
    const double isolab = bench::median(isolabFps), plain = bench::median(vtkFps);
    // The view while the camera moves, as the trackball style drives it: the interactor's desired
    // update rate (15/s) and the interactive quality (the sample distance times 4).
    view.setVolumeInteracting(true);
    const double stillRate = isolabWindow->GetDesiredUpdateRate();
    isolabWindow->SetDesiredUpdateRate(15);
    std::vector<double> movingFps;
    for (int r = 0; r < runs; ++r) movingFps.push_back(framesPerSecond(isolabWindow, isolabCamera, frames, [&] { view.render(); }));
    isolabWindow->SetDesiredUpdateRate(stillRate);
    view.setVolumeInteracting(false);
    const auto after = view.volumeRenderingStatus();
    // "OpenGL renderer string: llvmpipe (LLVM 15.0.6, 256 bits)" from VTK's report.
    std::string gl = plainWindow->ReportCapabilities() ? plainWindow->ReportCapabilities() : "";
    if (const auto at = gl.find("renderer string:"); at != std::string::npos) gl = gl.substr(at + 17, gl.find('\n', at) - at - 17);
    else gl = "unknown";
    std::printf("{\n  \"volume\": [%lld, %lld, %lld], \"scalar_type\": \"int16\", \"preset\": \"CT bone\",\n"
                "  \"pixels\": [%d, %d], \"sample_distance_mm\": %.3f, \"runs\": %d, \"frames_per_run\": %d,\n"
                "  \"isolab_mapper\": \"%s\", \"vtk_mapper\": \"%s\", \"renderer\": \"%s\",\n"
                "  \"isolab_fps\": %.3f, \"vtk_fps\": %.3f, \"ratio_isolab_over_vtk\": %.3f,\n"
                "  \"isolab_fps_while_moving\": %.3f\n}\n",
                static_cast<long long>(dims[0]), static_cast<long long>(dims[1]), static_cast<long long>(dims[2]), isolabPixels[0],
                isolabPixels[1], status.sampleDistanceMm, runs, frames, after.mapper.c_str(), modeName(mapper->GetLastUsedRenderMode()),
                gl.c_str(), isolab, plain, plain > 0 ? isolab / plain : 0, bench::median(movingFps));
    return 0;
}
