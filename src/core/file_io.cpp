#include "core/file_io.h"

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <cstring>

#include "core/error.h"

namespace grasp {

namespace {

void sync_folder(const std::string& folder) {
  const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd >= 0) {
    ::fsync(fd);
    ::close(fd);
  }
}

// Temporaries: ".grasp-tmp.<pid>.<n>" in the destination's folder.
constexpr const char* kTemporaryPrefix = ".grasp-tmp.";

// The writer's process id of a temporary named `name`, or 0 when the name is not one of ours:
// ".grasp-tmp.<pid>.<n>", or the earlier "<destination>.tmp.<pid>.<n>".
pid_t temporary_owner(const std::string& name) {
  size_t at;
  if (name.rfind(kTemporaryPrefix, 0) == 0) {
    at = std::strlen(kTemporaryPrefix);
  } else {
    at = name.rfind(".tmp.");
    if (at == std::string::npos || at == 0) return 0;
    at += 5;
  }
  const size_t dot = name.find('.', at);
  if (dot == std::string::npos || dot == at || dot + 1 == name.size()) return 0;
  for (size_t i = at; i < name.size(); ++i)
    if (i != dot && !std::isdigit(static_cast<unsigned char>(name[i]))) return 0;
  const long pid = std::strtol(name.c_str() + at, nullptr, 10);
  return pid > 0 && pid < (1L << 22) ? pid_t(pid) : 0;
}

}  // namespace

std::string parent_folder(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? "." : (slash == 0 ? "/" : path.substr(0, slash));
}

void remove_stale_temporaries(const std::string& folder) {
  DIR* dir = ::opendir(folder.c_str());
  if (dir == nullptr) return;
  while (const dirent* e = ::readdir(dir)) {
    const std::string name = e->d_name;
    const pid_t owner = temporary_owner(name);
    if (owner == 0 || owner == ::getpid()) continue;
    if (::kill(owner, 0) == 0 || errno != ESRCH) continue;  // alive (or not ours to judge)
    ::unlink((folder + "/" + name).c_str());
  }
  ::closedir(dir);
}

std::string read_file(const std::string& path, uint64_t max_bytes) {
  // Opened without blocking: opening a FIFO for reading would wait for a writer forever. Its
  // type is checked before any read; a regular file then reads as usual.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) fail(Status::kIo, "cannot open " + path + ": " + std::strerror(errno));
  struct stat st;
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    fail(Status::kIo, "cannot read " + path + ": not a regular file");
  }
  ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) & ~O_NONBLOCK);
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
  const std::string folder = parent_folder(path);
  const std::string tmp = (folder == "/" ? "" : folder) + "/" + kTemporaryPrefix + std::to_string(::getpid()) + "." +
                          std::to_string(counter++);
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
  sync_folder(parent_folder(path));
}

}  // namespace grasp
