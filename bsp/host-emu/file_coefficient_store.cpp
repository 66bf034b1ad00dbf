#include "bsp/host-emu/file_coefficient_store.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>

namespace rths {

FileCoefficientStore::FileCoefficientStore(const std::string& directory) : directory_(directory) {
  std::error_code error;
  std::filesystem::create_directories(directory, error);
  if (error) throw std::runtime_error("coefficient store '" + directory + "': cannot create the directory: " + error.message());
}

Status FileCoefficientStore::save(const CoefficientImage& image) {
  const std::string final_path = image_path();
  const std::string temporary = final_path + ".partial";
  auto failed = [&](const char* step) {
    last_error_ = temporary + ": " + step + ": " + std::strerror(errno);
    return Status::store_failed;
  };
  const int file = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (file < 0) return failed("open");
  const auto* bytes = reinterpret_cast<const char*>(&image);
  std::size_t written = 0;
  while (written < sizeof(image)) {
    const ssize_t n = ::write(file, bytes + written, sizeof(image) - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      ::close(file);
      return failed("write");
    }
    written += std::size_t(n);
  }
  if (::fsync(file) != 0) {
    ::close(file);
    return failed("fsync");
  }
  if (::close(file) != 0) return failed("close");
  if (std::rename(temporary.c_str(), final_path.c_str()) != 0) return failed("rename");
  // The rename itself is durable only once the directory is synced.
  const int directory = ::open(directory_.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (directory >= 0) {
    ::fsync(directory);
    ::close(directory);
  }
  last_error_.clear();
  return Status::ok;
}

bool FileCoefficientStore::load(CoefficientImage& image) {
  std::FILE* file = std::fopen(image_path().c_str(), "rb");
  if (file == nullptr) return false;
  const std::size_t read = std::fread(&image, 1, sizeof(image), file);
  const bool longer = std::fgetc(file) != EOF;
  std::fclose(file);
  return read == sizeof(image) && !longer;  // the caller validates the content
}

}  // namespace rths
