#include "core/file_io.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>

#include "core/error.h"

namespace grasp {

namespace {

std::string parent_of(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? "." : (slash == 0 ? "/" : path.substr(0, slash));
}

void sync_folder(const std::string& folder) {
  const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd >= 0) {
    ::fsync(fd);
    ::close(fd);
  }
}

}  // namespace

std::string read_file(const std::string& path, uint64_t max_bytes) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) fail(Status::kIo, "cannot open " + path + ": " + std::strerror(errno));
  struct stat st;
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    fail(Status::kIo, "cannot read " + path + ": not a regular file");
  }
  if (uint64_t(st.st_size) > max_bytes) {
    ::close(fd);
    fail(Status::kCorrupt, path + " is " + std::to_string(st.st_size) + " bytes, more than the " +
                               std::to_string(max_bytes) + " this kind of file may hold");
  }
  // One read into a buffer of the file's size.
  std::string bytes(size_t(st.st_size), '\0');
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t k = ::read(fd, &bytes[done], bytes.size() - done);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) break;
    done += size_t(k);
  }
  const int err = errno;
  ::close(fd);
  if (done != bytes.size()) fail(Status::kIo, "cannot read " + path + ": " + std::strerror(err));
  return bytes;
}

void write_file_atomically(const std::string& path, const std::string& bytes) {
  require(!path.empty(), "file path is empty");
  static std::atomic<uint64_t> counter{0};
  const std::string tmp = path + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail(Status::kIo, "cannot create " + tmp + ": " + std::strerror(errno));
  auto fail_io = [&](const std::string& what) {
    const int err = errno;
    ::close(fd);
    ::unlink(tmp.c_str());
    fail(Status::kIo, what + " " + tmp + ": " + std::strerror(err));
  };
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t k = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) fail_io("cannot write");
    done += size_t(k);
  }
  if (::fsync(fd) != 0) fail_io("cannot sync");
  if (::close(fd) != 0) {
    ::unlink(tmp.c_str());
    fail(Status::kIo, "cannot close " + tmp);
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    fail(Status::kIo, "cannot rename " + tmp + " to " + path + ": " + std::strerror(err));
  }
  sync_folder(parent_of(path));
}

}  // namespace grasp
