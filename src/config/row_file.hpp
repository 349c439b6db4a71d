// Result tables written a row at a time (runs.csv, sweep.csv), each row on disk before the
// next run or point counts as done, so that a killed campaign or sweep resumes from them.
#pragma once

#include <string>

namespace rocket6::config {

/// A file opened for appending rows. Every failure (open, write, sync: a full disk, a
/// read-only file) throws core::OutputError naming the file and the system's reason, which
/// every front end prints as one message with exit status 2.
class RowAppender {
 public:
  explicit RowAppender(const std::string& file);
  ~RowAppender();
  RowAppender(const RowAppender&) = delete;
  RowAppender& operator=(const RowAppender&) = delete;

  /// Appends `line` and a line break, and returns once both are on disk (fsync).
  void Append(const std::string& line);

 private:
  std::string file_;
  int fd_ = -1;
};

}  // namespace rocket6::config
