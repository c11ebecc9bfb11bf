// file_set.hpp - several output files written as one set: all of them or none.
//
// Each file is written completely to a temporary name in its own directory first;
// only when every temporary is complete are they renamed over the final names. On
// any failure the temporaries are removed, so a run never leaves a half-written
// file, nor a new trajectory.csv beside an old summary.json.
#pragma once

#include <functional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "jibsim/io/writers.hpp"  // ContentWriter

namespace jibsim::io {

/// One file of a set: where it goes and what it holds.
struct OutputFile {
  OutputFile(std::string path, std::string content) : path(std::move(path)), content(std::move(content)) {}
  OutputFile(std::string path, ContentWriter writer) : path(std::move(path)), writer(std::move(writer)) {}
  std::string path;
  std::string content;   ///< the whole content, unless `writer` is set
  ContentWriter writer;  ///< if set, streams the content instead of `content`
};

/// Writes every file via a temporary and rename(2). Throws InputError(path,
/// "output", ...) naming the file that could not be written; files already
/// renamed into place by a set whose later rename fails are removed again.
void write_files_atomically(const std::vector<OutputFile>& files);

}  // namespace jibsim::io
