#include "host-tools/report/atomic_file.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <unistd.h>

namespace rths::host {

AtomicFile::AtomicFile(std::string path, std::ios::openmode mode)
    : path_(std::move(path)), temporary_(path_ + ".partial-" + std::to_string(getpid())) {
  stream_.open(temporary_, mode | std::ios::out | std::ios::trunc);
  if (!stream_) throw std::runtime_error(path_ + ": cannot create the file (" + std::strerror(errno) + ")");
}

AtomicFile::~AtomicFile() {
  if (committed_) return;
  stream_.close();
  std::remove(temporary_.c_str());
}

void AtomicFile::commit() {
  stream_.flush();
  const bool written = static_cast<bool>(stream_);
  stream_.close();
  if (!written || stream_.fail()) {
    std::remove(temporary_.c_str());
    committed_ = true;
    throw std::runtime_error(path_ + ": write failed (disk full or not writable?)");
  }
  if (std::rename(temporary_.c_str(), path_.c_str()) != 0) {
    const std::string reason = std::strerror(errno);
    std::remove(temporary_.c_str());
    committed_ = true;
    throw std::runtime_error(path_ + ": cannot rename into place (" + reason + ")");
  }
  committed_ = true;
}

void write_file_atomically(const std::string& path, const std::string& text) {
  AtomicFile file(path);
  file.stream() << text;
  file.commit();
}

}  // namespace rths::host
