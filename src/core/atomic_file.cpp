// Whole-or-nothing output files (atomic_file.hpp).
#include "tubewatch/core/atomic_file.hpp"

#include <fstream>
#include <string>
#include <system_error>
#include <unistd.h>

#include "tubewatch/core/error.hpp"

namespace tubewatch {

void write_file_atomically(const std::filesystem::path& file, const std::function<void(std::ostream&)>& write) {
  // The process id keeps two processes writing the same file off each other's
  // temporary file; the last rename wins, and each rename is whole.
  std::filesystem::path tmp = file;
  tmp += ".partial-" + std::to_string(static_cast<long long>(::getpid()));
  auto discard = [&] {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
  };
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw Error("cannot write '" + file.string() + "': cannot create a file in its directory");
    try {
      write(out);
    } catch (...) {
      out.close();
      discard();
      throw;
    }
    out.flush();
    out.close();
    if (!out) {
      discard();
      throw Error("cannot write '" + file.string() + "': write error (disk full?)");
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, file, ec);
  if (ec) {
    discard();
    throw Error("cannot write '" + file.string() + "': " + ec.message());
  }
}

void write_file_atomically(const std::filesystem::path& file, std::string_view content) {
  write_file_atomically(file, [&](std::ostream& out) { out.write(content.data(), static_cast<std::streamsize>(content.size())); });
}

}  // namespace tubewatch
