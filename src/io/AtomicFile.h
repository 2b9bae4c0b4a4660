#pragma once

#include <functional>
#include <ostream>
#include <string>

namespace hitmap::io {

// Writes a file so that readers see either the old content or the whole new one, never a torn file:
// the content goes to "<path>.tmp.<pid>" first, is flushed, and is renamed over path.
// Throws hitmap::Error naming the path when it cannot be written.
void writeFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write);
void writeFileAtomically(const std::string& path, const std::string& content);

// Creates a directory and its parents; throws hitmap::Error naming the path on failure.
void makeDirectories(const std::string& path);

}  // namespace hitmap::io
