#pragma once
// Debian's VTK 9.1 renders only through X. Without a DISPLAY, a private Xvfb is started on a
// free display for this process and stopped when it exits; a user never types xvfb-run.
namespace hemo::render {

// Makes sure a display is usable; throws hemo::Error when there is none and Xvfb is missing.
void ensureDisplay();

}  // namespace hemo::render
