#include "config/language_code.h"

#include "config/toml_reader.h"

namespace vt::config {

bool IsLanguageCode(std::string_view code) {
  if (code.size() < 2 || code.size() > 16) return false;
  for (size_t i = 0; i < code.size(); ++i) {
    const char c = code[i];
    const bool letter = c >= 'a' && c <= 'z';
    if (!(letter || (c == '-' && i >= 2))) return false;
  }
  return true;
}

std::string_view PrimaryLanguage(std::string_view code) { return code.substr(0, code.find('-')); }

bool ReadLanguageCode(TableReader& t, std::string_view key, std::string* out) {
  std::string code;
  if (!t.String(key, &code, false, 16)) return false;
  if (!IsLanguageCode(code)) {
    t.Fail(key, TableReader::Quote(code) + " is not a language code like \"en\" or \"en-us\"");
    return false;
  }
  *out = std::move(code);
  return true;
}

}  // namespace vt::config
