// kaiten sequence: watch mode (`kaiten render --watch`). A scene rendered as a preview — one
// still and the contact sheet — into a folder with a page that shows them, and rendered
// again whenever the scene file, a file it includes or an OBJ it reads changes (inotify on
// their folders, so an editor that saves by renaming a new file into place is seen too).
// A scene that fails to load or render is said (one line, and on the page) and the watch
// goes on: the page keeps the last good images under the message.
//
// What is watched is what the last attempt read or tried, whether it rendered or not (an
// include that is broken or missing, an OBJ), each through its links to the file they name
// (a linked scene's target). A change is read only once the files have settled: no change
// for `settle` seconds, sizes and times the same, and none still open for writing since it
// was created or written (a scene removed and written again slowly is never read half-way).
//
// The folder holds index.html, preview.png, sheet.png and status.js, all through the one
// writer, held to the folder the watch took (device and inode, checked before every write):
// swapped for a link or a file, nothing is written there and each round says so; removed, it
// is made again with its page and the last images, said once; another folder in its place
// is taken as one given at the start. A file of its own that cannot be written (a status.js
// that became a folder) is said and left alone, and the watch goes on.
// The page polls status.js (a script, so it works from file:// with no server) and
// reloads itself when the preview's version changes; its title names the version, so a
// browser's tab, or a test through Chromium's remote debugging, sees each render.
#pragma once

#include <atomic>
#include <filesystem>
#include <functional>
#include <string>

#include "render.h"

namespace kaiten::sequence {

struct WatchRequest {
  RenderRequest render;                    // the scene, its --set, size, samples, scale, lang, threads
  std::filesystem::path out;               // the preview's folder (default out/<scene name>-preview/)
  int frame = -1;                          // the still (default the figure's still: its poster frame, composed where the scene asks)
  double settle = 0.1;                     // seconds without another change before rendering again
  // A line for each render ("rendered a: frame 30 of 61 ... in 0.41 s"), and one for each
  // error of the scene or of a file it cannot write, and each warning, which the watch
  // survives. A notice (its folder made again) goes to render.on_notice.
  std::function<void(const std::string&)> on_line, on_error;
  // Set it (any thread, a signal handler): the watch returns after the round in hand.
  const std::atomic<bool>* stop = nullptr;
  int rounds = 0;                          // stop after this many renders (0: until stopped), for tests
};

// Renders the preview, then again on every change, until stopped. Throws for what no
// change of the scene can mend (the folder cannot be made, locked or written at the start,
// inotify cannot start).
void watch(const WatchRequest& request);

}  // namespace kaiten::sequence
