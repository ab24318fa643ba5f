#pragma once
// What the scene and the plot share: the PNG writer and the colours of cells and series.
#include <string>

class vtkRenderWindow;

namespace hemo::render {

// The window's present image as a PNG (temporary name, then renamed).
void savePng(vtkRenderWindow* window, const std::string& path);

// Colours of cells and series, in turn.
extern const double palette[6][3];

}  // namespace hemo::render
