#pragma once
// Debian's VTK 9.1 renders only through X. Without a DISPLAY, a private Xvfb is started on a
// free display for this process and stopped when it exits; a user never types xvfb-run.
namespace hemo::render {

// Makes sure a display is usable; throws hemo::Error when there is none and Xvfb is missing.
void ensureDisplay();

// The one X connection every picture of this process draws through (an X11 Display*, opened
// once by ensureDisplay): a render window given it opens no connection of its own, so no
// picture depends on connecting again while other processes start and stop their servers.
void* sharedDisplay();

}  // namespace hemo::render
