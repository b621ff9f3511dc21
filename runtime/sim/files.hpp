// Directories and files of a run's output, with one-line messages: a path
// that cannot be created or written is named with the option it came from
// and the system's reason, never the library's text.
#pragma once

#include "sim/parse.hpp"

#include <fmt/format.h>

#include <cctype>
#include <filesystem>
#include <string>
#include <system_error>

#include <unistd.h>

namespace tfgen::rt {

// "permission denied", "not a directory", ... (the system's reason, lower case).
inline std::string io_reason(const std::error_code& ec) {
  std::string r = ec.message();
  if (!r.empty()) r[0] = static_cast<char>(std::tolower(static_cast<unsigned char>(r[0])));
  return r;
}

// "cannot write PATH (reason)" for an error of std::filesystem.
inline std::string io_message(const std::filesystem::filesystem_error& e) {
  const std::string path = e.path1().empty() ? std::string("the output") : e.path1().string();
  return fmt::format("cannot write {} ({})", path, io_reason(e.code()));
}

// Creates `dir` and its parents; BadInput "OPTION DIR: cannot create the
// directory (reason)" when it cannot.
inline void create_output_dir(const std::filesystem::path& dir, const std::string& option) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir))
    throw BadInput(fmt::format("{} {}: cannot create the directory ({})", option, dir.string(),
                               ec ? io_reason(ec) : "a file of that name exists"));
}

// Whether `dir` can be created, without creating it (so that a command
// refused later leaves nothing): its nearest existing ancestor must be a
// writable directory. BadInput as create_output_dir's otherwise.
inline void check_output_dir(const std::filesystem::path& dir, const std::string& option) {
  std::error_code ec;
  std::filesystem::path p = std::filesystem::absolute(dir, ec);
  while (!p.empty() && !std::filesystem::exists(p, ec) && p != p.parent_path()) p = p.parent_path();
  std::string why;
  if (!std::filesystem::is_directory(p, ec)) why = "not a directory";
  else if (::access(p.c_str(), W_OK) != 0) why = "permission denied";
  if (!why.empty())
    throw BadInput(fmt::format("{} {}: cannot create the directory ({})", option, dir.string(), why));
}

}  // namespace tfgen::rt
