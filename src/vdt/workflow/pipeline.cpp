#include "vdt/workflow/pipeline.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "vdt/core/error.hpp"

namespace vdt::workflow {

PipelineResult refine_verify_export(const Program& program, const Scene& scene,
                                    const RobotModel& robot, const PipelineOptions& options) {
  PipelineResult out;
  out.refined = refine_program(program, options.refine,
                               replay_shortcut_check(program, scene, robot, options.verify));
  out.report = verify_program(out.refined.program, scene, robot, options.verify);
  out.exported = export_program(out.refined.program, robot, options.export_options);
  return out;
}

ShortcutCheck shortcut_check_for(const Program& program, const Scene* scene,
                                 const RobotModel& robot, std::string* warning) {
  if (scene)
    return replay_shortcut_check(program, *scene, robot);
  if (warning)
    *warning = "the program embeds no scene: shortcuts are checked for joint ranges only";
  return joint_range_check(robot);
}

namespace {

[[noreturn]] void fail(const std::string& path, const std::string& what, int err) {
  throw InputError({path, 0, ""}, what + ": " + std::strerror(err));
}

// Writes `contents` to a new file `tmp` (created exclusively, no symlink followed) and syncs it.
void write_new_file(const std::string& tmp, const std::string& target,
                    const std::string& contents) {
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd < 0)
    fail(target, "cannot write", errno);
  size_t done = 0;
  while (done < contents.size()) {
    const ssize_t n = ::write(fd, contents.data() + done, contents.size() - done);
    if (n < 0 && errno == EINTR)
      continue;
    if (n < 0) {
      const int err = errno;
      ::close(fd);
      ::unlink(tmp.c_str());
      fail(target, "write failed", err);
    }
    done += static_cast<size_t>(n);
  }
  ::fsync(fd);
  ::close(fd);
}

}  // namespace

void write_files_together(const std::vector<std::pair<std::string, std::string>>& files) {
  const std::string suffix = ".tmp." + std::to_string(::getpid());
  // 1. Every new content in its temporary file.
  std::vector<std::string> written;
  try {
    for (const auto& [path, contents] : files) {
      write_new_file(path + suffix, path, contents);
      written.push_back(path + suffix);
    }
  } catch (...) {
    for (const std::string& tmp : written)
      ::unlink(tmp.c_str());
    throw;
  }
  // 2. The old contents kept aside (a hard link), to put back on failure.
  std::vector<bool> had_old(files.size(), false);
  for (size_t i = 0; i < files.size(); ++i)
    had_old[i] = ::link(files[i].first.c_str(), (files[i].first + suffix + ".old").c_str()) == 0;
  // 3. The renames; on a failure the earlier targets get their old contents back.
  for (size_t i = 0; i < files.size(); ++i) {
    if (std::rename((files[i].first + suffix).c_str(), files[i].first.c_str()) == 0)
      continue;
    const int err = errno;
    for (size_t k = 0; k < i; ++k) {
      const std::string old = files[k].first + suffix + ".old";
      if (had_old[k])
        std::rename(old.c_str(), files[k].first.c_str());
      else
        ::unlink(files[k].first.c_str());
    }
    for (size_t k = i; k < files.size(); ++k) {
      ::unlink((files[k].first + suffix).c_str());
      ::unlink((files[k].first + suffix + ".old").c_str());
    }
    fail(files[i].first, "rename failed", err);
  }
  for (size_t i = 0; i < files.size(); ++i)
    if (had_old[i])
      ::unlink((files[i].first + suffix + ".old").c_str());
}

std::vector<std::string> write_export(const std::string& path, const ExportResult& exported) {
  std::vector<std::pair<std::string, std::string>> files{{path, exported.text}};
  if (!exported.meta.empty())
    files.emplace_back(path + ".meta.json", exported.meta);
  write_files_together(files);
  std::vector<std::string> paths;
  for (const auto& f : files)
    paths.push_back(f.first);
  return paths;
}

}  // namespace vdt::workflow
