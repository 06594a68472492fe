#pragma once
// Output files written whole or not at all. Every file tubewatch writes (flight
// logs, paths, trees, scenes, models, reports, mission summaries) goes through
// write_file_atomically, so a failed or interrupted run never leaves a partial
// file where a complete one is expected, nor replaces a good one with it.
//
// How: the content goes to a temporary file beside the target (same directory, so
// same file system), which is flushed, closed and then renamed onto the target.
// POSIX rename(2) replaces the target in one step: a reader sees either the old
// file or the new one, never a mixture. On any failure (the writer throws, a write
// or close error, the rename) the temporary file is removed and the target is left
// as it was.
#include <filesystem>
#include <functional>
#include <ostream>
#include <string_view>

namespace tubewatch {

/// Calls `write` on a stream to a temporary file beside `file`, then renames it
/// onto `file`. Throws Error naming `file` on an I/O failure; an exception from
/// `write` propagates unchanged. Either way nothing of the new content remains.
void write_file_atomically(const std::filesystem::path& file, const std::function<void(std::ostream&)>& write);

/// The same with the whole content given.
void write_file_atomically(const std::filesystem::path& file, std::string_view content);

}  // namespace tubewatch
