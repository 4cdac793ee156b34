// Strict JSON for every reader of the project's files: nlohmann-json's
// parser (no comments, trailing commas, hex or trailing garbage), and no
// object that names a key twice, which the parser would let the last one win
// (a second "ops" silently replacing the first).
#pragma once
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

namespace s2f {

// False with `error` = "not valid JSON" or "the key \"K\" appears twice in one
// object". Json: nlohmann::json or nlohmann::ordered_json.
template <class Json>
bool json_parse_strict(const std::string& text, Json& out, std::string& error) {
  std::vector<std::set<std::string>> keys;  // one set per object being read
  std::string twice;
  const typename Json::parser_callback_t seen = [&](int, typename Json::parse_event_t event, Json& parsed) {
    if (event == Json::parse_event_t::object_start) keys.emplace_back();
    else if (event == Json::parse_event_t::object_end && !keys.empty()) keys.pop_back();
    else if (event == Json::parse_event_t::key && !keys.empty() && twice.empty() &&
             !keys.back().insert(parsed.template get<std::string>()).second)
      twice = parsed.template get<std::string>();
    return true;
  };
  out = Json::parse(text, seen, /*allow_exceptions=*/false);
  if (out.is_discarded()) return error = "not valid JSON", false;
  if (!twice.empty()) {
    out = Json();
    return error = "the key \"" + twice + "\" appears twice in one object", false;
  }
  return true;
}

}  // namespace s2f
