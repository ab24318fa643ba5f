#include "core/render/picture_files.hpp"

#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkRenderWindow.h>
#include <vtkWindowToImageFilter.h>

#include "core/base/atomic_file.hpp"

namespace hemo::render {

void savePng(vtkRenderWindow* window, const std::string& path) {
  vtkNew<vtkWindowToImageFilter> grab;
  grab->SetInput(window);
  grab->Update();
  writeThroughTemporary(
      path,
      [&](const std::string& tmp) {
        vtkNew<vtkPNGWriter> writer;
        writer->SetFileName(tmp.c_str());
        writer->SetInputConnection(grab->GetOutputPort());
        writer->Write();
      },
      ".png");
}

const double palette[6][3] = {{0.80, 0.15, 0.15}, {0.15, 0.35, 0.80}, {0.10, 0.60, 0.25},
                              {0.85, 0.55, 0.10}, {0.50, 0.20, 0.65}, {0.10, 0.60, 0.65}};

}  // namespace hemo::render
