#include "config/row_file.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "core/error.hpp"

namespace rocket6::config {

RowAppender::RowAppender(const std::string& file) : file_(file) {
  fd_ = ::open(file_.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    throw core::OutputError(fmt::format("cannot write {}: {}", file_, std::strerror(errno)));
  }
}

RowAppender::~RowAppender() {
  if (fd_ >= 0) ::close(fd_);
}

void RowAppender::Append(const std::string& line) {
  const std::string text = line + "\n";
  std::size_t written = 0;
  while (written < text.size()) {
    const ssize_t n = ::write(fd_, text.data() + written, text.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      throw core::OutputError(fmt::format("error writing {}: {}", file_, std::strerror(errno)));
    }
    written += static_cast<std::size_t>(n);
  }
  if (::fsync(fd_) != 0) {
    throw core::OutputError(fmt::format("error syncing {}: {}", file_, std::strerror(errno)));
  }
}

}  // namespace rocket6::config
