#include "vdt/workflow/pipeline.hpp"

#include "vdt/core/atomic_file.hpp"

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

std::vector<std::string> write_export(const std::string& path, const ExportResult& exported) {
  std::vector<std::pair<std::string, std::string>> files{{path, exported.text}};
  if (!exported.meta.empty())
    files.emplace_back(path + ".meta.json", exported.meta);
  write_files_atomically(files);
  std::vector<std::string> paths;
  for (const auto& f : files)
    paths.push_back(f.first);
  return paths;
}

}  // namespace vdt::workflow
