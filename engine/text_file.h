// Text files as the front ends read and write them, through the engine (ui/
// reaches base/ only here): whole reads with base's caps and messages,
// atomic writes, strict JSON.
#pragma once
#include <nlohmann/json.hpp>
#include <string>

namespace s2f::engine {

// "PATH: why" on failure (missing, a folder, larger than base reads).
bool read_text_file(const std::string& path, std::string& text, std::string& error);
// A temporary beside `path`, flushed, then renamed over it.
bool write_text_file(const std::string& path, const std::string& text, std::string& error);
// nlohmann-json's strict parser refusing a key named twice in one object (base/json_strict.h).
bool parse_json(const std::string& text, nlohmann::json& out, std::string& error);

}  // namespace s2f::engine
