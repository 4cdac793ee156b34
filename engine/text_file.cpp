#include "engine/text_file.h"

#include "base/file.h"
#include "base/json_strict.h"

namespace s2f::engine {

bool read_text_file(const std::string& path, std::string& text, std::string& error) {
  return read_whole_file(path, text, error);
}

bool write_text_file(const std::string& path, const std::string& text, std::string& error) {
  return write_file_atomically(path, text, error);
}

bool parse_json(const std::string& text, nlohmann::json& out, std::string& error) {
  return json_parse_strict(text, out, error);
}

}  // namespace s2f::engine
