#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace rocket6::config {

/// Reads the whole of a file a user named, refusing with core::InputError naming the file:
/// a path that does not exist ("<what> not found"), one the system will not open (its reason,
/// e.g. a loop of symbolic links or a permission), a directory or any other file that is not
/// a regular file (a FIFO would block the reader forever), and a file larger than max_bytes
/// (refused from its size, before anything is allocated). `what` names the kind of file in
/// the messages, e.g. "scenario file", "table file".
std::string ReadUserFile(const std::string& file, std::string_view what, std::uintmax_t max_bytes);

/// The whole of a file rocket6 wrote itself (campaign.json, runs.csv, summary.json), or nothing
/// when it cannot be opened: each caller says why in its own terms. Something other than a
/// regular file in its place (a FIFO, a device, a directory) is refused with core::InputError
/// naming the file, without blocking: rocket6 never waits on a pipe it did not make.
std::optional<std::string> ReadFileBytes(const std::string& file);

/// ReadFileBytes, refusing a file it cannot open with std::runtime_error "cannot read <file>".
std::string ReadWholeFile(const std::string& file);

/// The checks of ReadUserFile without reading: throws as it would.
void CheckUserFile(const std::string& file, std::string_view what, std::uintmax_t max_bytes);

/// Checks that text is text: UTF-8 without control characters other than tab, line feed
/// and carriage return (YAML 1.2's printable set), so that a binary file is refused whole
/// instead of parsed into nonsense. Otherwise throws core::InputError at the line and column
/// (1-based, in bytes) of the first offending byte.
void CheckText(std::string_view text, const std::string& file);

/// Writes text to file through a temporary file in the same directory and a rename, so that
/// readers see the old file or the whole new one. An existing target that is not a regular file
/// (a device such as /dev/full, a FIFO) is refused with core::InputError. verify, when given, is
/// called with the temporary file's path before the rename; whatever it throws aborts the write
/// (the temporary file is removed). A missing directory is an InputError.
void WriteFileAtomically(const std::string& file, const std::string& text,
                         const std::function<void(const std::string&)>& verify = {});

/// Writes text to a file (created or truncated); throws core::OutputError when it could not.
void WriteTextFile(const std::string& file, const std::string& text);

/// Refuses (core::InputError naming `out`) an output file that is one of the inputs: no
/// output ever replaces an input.
void CheckNotAnInput(const std::string& out, const std::vector<std::string>& inputs);

}  // namespace rocket6::config
