#include "config/program_file.h"

#include <utility>

#include "config/error_log.h"
#include "config/program_reader.h"
#include "config/toml_reader.h"

namespace vt::config {

Result<ProgramFile> LoadProgramFile(const std::string& path, std::vector<Error>* all_errors) {
  ErrorLog log;
  ProgramFile file;
  Result<TomlDocument> document = ParseTomlFile(path);
  if (!document) {
    log.Add(document.error(), document.error().line);
    return log.Conclude(std::move(file), all_errors);
  }
  TableReader root(document->root, "", *document, &log);
  root.String("patient_id", &file.patient_id, false, 64);
  ReadProgramTable(root, &file.program);
  root.Finish();
  return log.Conclude(std::move(file), all_errors);
}

}  // namespace vt::config
