// output_directory.cpp - create, check and lock an output directory; remove what was
// created here if it stayed empty (output_directory.hpp).
#include "output_directory.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <system_error>

#include "jibsim/util/error.hpp"

namespace jibsim::cli {

namespace fs = std::filesystem;

OutputDirectory::OutputDirectory(const std::string& dir, Create create, Lock lock) : dir_(dir) {
  // the missing directories, outermost first, then all of them at once
  std::error_code ec;
  if (create == Create::yes) {
    for (fs::path p = fs::absolute(dir, ec).lexically_normal(); !p.empty() && !fs::exists(p, ec);
         p = p.parent_path()) {
      created_.insert(created_.begin(), p);
      if (p == p.parent_path()) break;
    }
    fs::create_directories(dir, ec);
    if (ec) throw InputError(dir, "output", "", "cannot create the output directory: " + ec.message());
  }
  if (create == Create::no && !fs::exists(dir, ec))
    throw InputError(dir, "", "", "no such directory");
  if (!fs::is_directory(dir, ec)) throw InputError(dir, "output", "", "not a directory");
  if (::access(dir.c_str(), W_OK | X_OK) != 0)
    throw InputError(dir, "output", "", "the output directory is not writable");

  // one writer: the lock, or a refusal when another command holds it
  if (lock == Lock::no) return;
  fd_ = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd_ < 0) throw InputError(dir, "output", "", std::string("cannot open the output directory: ") + std::strerror(errno));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    ::close(fd_);
    fd_ = -1;
    created_.clear();  // not ours to remove: the other command works in it
    throw InputError(dir, "output", "",
                     err == EWOULDBLOCK
                         ? "another jibsim command is writing to this directory; wait for it to end or choose another"
                         : std::string("cannot lock the output directory: ") + std::strerror(err));
  }
}

OutputDirectory::~OutputDirectory() {
  // what was made here and is still empty goes, innermost first (rmdir refuses the rest)
  for (auto it = created_.rbegin(); it != created_.rend(); ++it) ::rmdir(it->c_str());
  if (fd_ >= 0) ::close(fd_);
}

}  // namespace jibsim::cli
