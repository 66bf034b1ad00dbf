#pragma once
#include <fstream>
#include <string>
// A result file written under a temporary name beside its final one and renamed into place only
// when every byte was written: a reader (or a lab engineer after a crash) sees the old file or
// the complete new one, never a half-written or empty file. Every write is checked: commit()
// throws naming the file if anything failed (disk full, a folder that vanished), and a file
// never committed is removed.
namespace rths::host {

class AtomicFile {
 public:
  explicit AtomicFile(std::string path, std::ios::openmode mode = std::ios::out);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ofstream& stream() { return stream_; }
  template <class T>
  AtomicFile& operator<<(const T& value) {
    stream_ << value;
    return *this;
  }
  // Flushes, closes, checks and renames into place; throws std::runtime_error naming the file.
  void commit();
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::string temporary_;
  std::ofstream stream_;
  bool committed_ = false;
};

// Writes `text` to `path` atomically (as above).
void write_file_atomically(const std::string& path, const std::string& text);

}  // namespace rths::host
