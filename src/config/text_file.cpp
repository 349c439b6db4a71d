#include "config/text_file.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "core/error.hpp"

namespace rocket6::config {
namespace fs = std::filesystem;
namespace {

[[noreturn]] void Refuse(const std::string& file, const std::string& message) {
  throw core::InputError({file, 0, 0, ""}, message);
}

const char* FileTypeName(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISSOCK(mode)) return "a socket";
  if (S_ISCHR(mode) || S_ISBLK(mode)) return "a device";
  return "not a regular file";
}

// Closes the descriptor on every path out of ReadUserFile.
class Descriptor {
 public:
  explicit Descriptor(int fd) : fd_(fd) {}
  ~Descriptor() {
    if (fd_ >= 0) ::close(fd_);
  }
  Descriptor(Descriptor&& other) noexcept : fd_(other.fd_) { other.fd_ = -1; }
  Descriptor(const Descriptor&) = delete;
  Descriptor& operator=(const Descriptor&) = delete;
  Descriptor& operator=(Descriptor&&) = delete;
  int get() const { return fd_; }

 private:
  int fd_;
};

// Length of the UTF-8 sequence starting with lead byte c (0 if c cannot start one).
int Utf8Length(unsigned char c) {
  if (c < 0x80) return 1;
  if (c >= 0xC2 && c <= 0xDF) return 2;
  if (c >= 0xE0 && c <= 0xEF) return 3;
  if (c >= 0xF0 && c <= 0xF4) return 4;
  return 0;
}

// Whether text[i, i + n) is a valid UTF-8 sequence of length n (no overlong forms, no
// surrogates, nothing above U+10FFFF).
bool ValidUtf8(std::string_view text, std::size_t i, int n) {
  if (i + n > text.size()) return false;
  const auto b = [&](std::size_t k) { return static_cast<unsigned char>(text[i + k]); };
  for (int k = 1; k < n; ++k) {
    if ((b(k) & 0xC0) != 0x80) return false;
  }
  if (n == 3 && b(0) == 0xE0 && b(1) < 0xA0) return false;
  if (n == 3 && b(0) == 0xED && b(1) > 0x9F) return false;
  if (n == 4 && b(0) == 0xF0 && b(1) < 0x90) return false;
  if (n == 4 && b(0) == 0xF4 && b(1) > 0x8F) return false;
  return true;
}

// Opens a file a user named for reading and checks it is a regular file of at most
// max_bytes; returns the descriptor and its size.
Descriptor OpenUserFile(const std::string& file, std::string_view what, std::uintmax_t max_bytes,
                        std::uintmax_t& size) {
  // O_NONBLOCK: opening a FIFO must not wait for a writer; fstat below then refuses it.
  Descriptor fd(::open(file.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY));
  if (fd.get() < 0) {
    const int err = errno;
    if (err == ENOENT || err == ENOTDIR) Refuse(file, fmt::format("{} not found", what));
    Refuse(file, fmt::format("cannot read {}: {}", what, std::strerror(err)));
  }
  struct stat st {};
  if (::fstat(fd.get(), &st) != 0) {
    Refuse(file, fmt::format("cannot read {}: {}", what, std::strerror(errno)));
  }
  if (S_ISDIR(st.st_mode)) Refuse(file, fmt::format("is a directory, expected a {}", what));
  if (!S_ISREG(st.st_mode)) {
    Refuse(file,
           fmt::format("is {}, expected a {} (a regular file)", FileTypeName(st.st_mode), what));
  }
  size = static_cast<std::uintmax_t>(st.st_size);
  if (size > max_bytes) {
    Refuse(file,
           fmt::format("file too large for a {} ({} bytes; at most {})", what, size, max_bytes));
  }
  return fd;
}

}  // namespace

void CheckUserFile(const std::string& file, std::string_view what, std::uintmax_t max_bytes) {
  std::uintmax_t size = 0;
  OpenUserFile(file, what, max_bytes, size);
}

std::optional<std::string> ReadFileBytes(const std::string& file) {
  // O_NONBLOCK: a FIFO put in place of one of rocket6's files must not block the reader.
  const Descriptor fd(::open(file.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY));
  if (fd.get() < 0) return std::nullopt;
  struct stat st {};
  if (::fstat(fd.get(), &st) != 0) return std::nullopt;
  if (!S_ISREG(st.st_mode)) {
    Refuse(file, fmt::format("is {}, expected the regular file rocket6 wrote here",
                             FileTypeName(st.st_mode)));
  }
  std::string text;
  std::array<char, 1 << 16> buffer{};
  while (true) {
    const ssize_t n = ::read(fd.get(), buffer.data(), buffer.size());
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) Refuse(file, fmt::format("error reading the file: {}", std::strerror(errno)));
    if (n == 0) break;
    text.append(buffer.data(), static_cast<std::size_t>(n));
  }
  return text;
}

std::string ReadWholeFile(const std::string& file) {
  std::optional<std::string> text = ReadFileBytes(file);
  if (!text) throw std::runtime_error(fmt::format("cannot read {}", file));
  return *std::move(text);
}

std::string ReadUserFile(const std::string& file, std::string_view what, std::uintmax_t max_bytes) {
  std::uintmax_t size = 0;
  const Descriptor fd = OpenUserFile(file, what, max_bytes, size);
  std::string text(size, '\0');
  std::size_t got = 0;
  // A file that grows while read is cut at its size; one that shrinks ends early.
  while (got < text.size()) {
    const ssize_t n = ::read(fd.get(), text.data() + got, text.size() - got);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) Refuse(file, fmt::format("error reading {}: {}", what, std::strerror(errno)));
    if (n == 0) break;
    got += static_cast<std::size_t>(n);
  }
  text.resize(got);
  return text;
}

void CheckText(std::string_view text, const std::string& file) {
  int line = 1;
  std::size_t line_start = 0;
  for (std::size_t i = 0; i < text.size();) {
    const auto c = static_cast<unsigned char>(text[i]);
    const int column = static_cast<int>(i - line_start) + 1;
    if (c == '\n') {
      ++line;
      line_start = ++i;
      continue;
    }
    if (c == 0) {
      throw core::InputError({file, line, column, ""}, "not a text file (contains a NUL byte)");
    }
    if ((c < 0x20 && c != '\t' && c != '\r') || c == 0x7F) {
      throw core::InputError({file, line, column, ""},
                             fmt::format("not a text file (control character 0x{:02x})", c));
    }
    const int n = Utf8Length(c);
    if (n == 0 || !ValidUtf8(text, i, n)) {
      throw core::InputError({file, line, column, ""},
                             fmt::format("not UTF-8 text (byte 0x{:02x})", c));
    }
    i += static_cast<std::size_t>(n);
  }
}

void WriteFileAtomically(const std::string& file, const std::string& text,
                         const std::function<void(const std::string&)>& verify) {
  const fs::path target(file);
  const fs::path dir = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    throw core::InputError({file, 0, 0, ""},
                           fmt::format("output directory {} does not exist", dir.string()));
  }
  if (fs::is_directory(target, ec)) {
    throw core::InputError({file, 0, 0, ""}, "is a directory, expected an output file name");
  }
  // A device, FIFO or socket is not replaced by a regular file (the rename would do it).
  const fs::file_status st = fs::status(target, ec);
  if (fs::exists(st) && !fs::is_regular_file(st)) {
    throw core::InputError(
        {file, 0, 0, ""},
        fmt::format("is {}, not a regular file: refusing to replace it with an output file",
                    fs::is_character_file(st) ? "a character device"
                    : fs::is_block_file(st)   ? "a block device"
                    : fs::is_fifo(st)         ? "a FIFO (named pipe)"
                                              : "not a regular file"));
  }
  const fs::path temp = dir / fmt::format(".{}.tmp-{}", target.filename().string(), ::getpid());
  {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    if (!out) {
      throw core::OutputError(
          fmt::format("cannot write {}: {}", temp.string(), std::strerror(errno)));
    }
    out << text;
    out.close();
    if (!out) {
      const int err = errno;
      fs::remove(temp, ec);
      throw core::OutputError(fmt::format("error writing {}: {}", file, std::strerror(err)));
    }
  }
  if (verify) {
    try {
      verify(temp.string());
    } catch (...) {
      fs::remove(temp, ec);
      throw;
    }
  }
  fs::rename(temp, target, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(temp, ignored);
    throw core::OutputError(
        fmt::format("cannot move {} to {}: {}", temp.string(), file, ec.message()));
  }
}

void WriteTextFile(const std::string& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary);
  out << text;
  out.close();
  if (!out)
    throw core::OutputError(fmt::format("error writing {}: {}", file, std::strerror(errno)));
}

void CheckNotAnInput(const std::string& out, const std::vector<std::string>& inputs) {
  std::error_code ec;
  for (const auto& in : inputs) {
    const bool same = fs::equivalent(out, in, ec) || fs::weakly_canonical(fs::absolute(out), ec) ==
                                                         fs::weakly_canonical(fs::absolute(in), ec);
    if (same) {
      throw core::InputError({out, 0, 0, ""},
                             fmt::format("is an input ({}): refusing to replace it with an output "
                                         "(choose another --out)",
                                         in));
    }
  }
}

}  // namespace rocket6::config
