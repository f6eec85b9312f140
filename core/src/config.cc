#include "nomo/core/config.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include <toml++/toml.h>

namespace nomo {
namespace {

std::string FormatNumber(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

}  // namespace

ConfigDocument::ConfigDocument(std::string file, std::unique_ptr<toml::table> root)
    : file_(std::move(file)), root_(std::move(root)) {}

ConfigDocument::~ConfigDocument() = default;

Result<std::unique_ptr<ConfigDocument>> ConfigDocument::Parse(std::string_view text, const std::string& name) {
  try {
    auto table = std::make_unique<toml::table>(toml::parse(text, name));
    return std::unique_ptr<ConfigDocument>(new ConfigDocument(name, std::move(table)));
  } catch (const toml::parse_error& e) {
    const auto& where = e.source().begin;
    return Error{name + ":" + std::to_string(where.line) + ":" + std::to_string(where.column) + ": " +
                 std::string(e.description())};
  }
}

Result<std::unique_ptr<ConfigDocument>> ConfigDocument::Load(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return Error{file + ": cannot open config file"};
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) return Error{file + ": read error"};
  return Parse(text.str(), file);
}

ConfigTable ConfigDocument::Root() {
  MarkUsed(root_.get());
  return ConfigTable(this, root_.get(), "");
}

void ConfigDocument::MarkUsed(const toml::node* node) { used_.push_back(node); }

Status ConfigDocument::Finish() {
  std::sort(used_.begin(), used_.end());
  const auto is_used = [this](const toml::node* n) { return std::binary_search(used_.begin(), used_.end(), n); };
  // Walk every table that was read; any child no reader touched is unknown.
  std::vector<std::pair<const toml::table*, std::string>> todo{{root_.get(), ""}};
  while (!todo.empty()) {
    auto [table, prefix] = todo.back();
    todo.pop_back();
    for (auto&& [key, node] : *table) {
      const std::string path = prefix.empty() ? std::string(key.str()) : prefix + "." + std::string(key.str());
      if (!is_used(&node)) {
        const auto& where = key.source().begin;
        errors_.push_back(file_ + ":" + std::to_string(where.line) + ":" + std::to_string(where.column) +
                          ": unknown key \"" + path + "\"");
        continue;
      }
      if (const auto* sub = node.as_table()) todo.emplace_back(sub, path);
      if (const auto* arr = node.as_array()) {
        for (std::size_t i = 0; i < arr->size(); ++i) {
          if (const auto* elem = arr->get(i)->as_table(); elem && is_used(elem)) {
            todo.emplace_back(elem, path + "[" + std::to_string(i) + "]");
          }
        }
      }
    }
  }
  if (errors_.empty()) return Ok{};
  std::string all;
  for (const auto& e : errors_) {
    if (!all.empty()) all += '\n';
    all += e;
  }
  return Error{all};
}

std::string ConfigTable::Where(const toml::node* node) const {
  const auto& where = (node ? node : table_)->source().begin;
  return doc_->file_ + ":" + std::to_string(where.line) + ":" + std::to_string(where.column);
}

std::string ConfigTable::Location() const { return Where(nullptr); }

std::string ConfigTable::KeyPath(std::string_view key) const {
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

bool ConfigTable::Has(std::string_view key) const { return table_->get(key) != nullptr; }

std::vector<std::string> ConfigTable::Keys() const {
  std::vector<std::pair<toml::source_position, std::string>> keys;
  for (auto&& [key, node] : *table_) keys.emplace_back(key.source().begin, std::string(key.str()));
  std::sort(keys.begin(), keys.end(), [](const auto& a, const auto& b) {
    return a.first.line != b.first.line ? a.first.line < b.first.line : a.first.column < b.first.column;
  });
  std::vector<std::string> out;
  for (auto& k : keys) out.push_back(std::move(k.second));
  return out;
}

const toml::node* ConfigTable::Get(std::string_view key) {
  const toml::node* node = table_->get(key);
  if (node) doc_->MarkUsed(node);
  return node;
}

void ConfigTable::MissingKey(std::string_view key) {
  if (!absent_) doc_->AddError(Where(nullptr) + ": missing key \"" + KeyPath(key) + "\"");
}

void ConfigTable::Fail(std::string_view key, const std::string& message) {
  const toml::node* node = table_->get(key);
  doc_->AddError(Where(node) + ": " + message);
}

std::optional<double> ConfigTable::OptionalDouble(std::string_view key, double min, double max) {
  const toml::node* node = Get(key);
  if (!node) return std::nullopt;
  std::optional<double> v;
  if (node->is_floating_point() || node->is_integer()) v = node->value<double>();
  if (!v) {
    doc_->AddError(Where(node) + ": " + KeyPath(key) + " must be a number");
    return std::nullopt;
  }
  if (!std::isfinite(*v) || *v < min || *v > max) {
    doc_->AddError(Where(node) + ": " + KeyPath(key) + " = " + FormatNumber(*v) + " is out of range [" +
                   FormatNumber(min) + ", " + FormatNumber(max) + "]");
    return std::nullopt;
  }
  return v;
}

double ConfigTable::Double(std::string_view key, double min, double max, double fallback) {
  if (!Has(key)) {
    MissingKey(key);
    return fallback;
  }
  return OptionalDouble(key, min, max).value_or(fallback);
}

std::int64_t ConfigTable::Int(std::string_view key, std::int64_t min, std::int64_t max, std::int64_t fallback) {
  const toml::node* node = Get(key);
  if (!node) {
    MissingKey(key);
    return fallback;
  }
  const auto* v = node->as_integer();
  if (!v) {
    doc_->AddError(Where(node) + ": " + KeyPath(key) + " must be an integer");
    return fallback;
  }
  const std::int64_t i = v->get();
  if (i < min || i > max) {
    doc_->AddError(Where(node) + ": " + KeyPath(key) + " = " + std::to_string(i) + " is out of range [" +
                   std::to_string(min) + ", " + std::to_string(max) + "]");
    return fallback;
  }
  return i;
}

bool ConfigTable::Bool(std::string_view key, bool fallback) {
  const toml::node* node = Get(key);
  if (!node) {
    MissingKey(key);
    return fallback;
  }
  const auto* v = node->as_boolean();
  if (!v) {
    doc_->AddError(Where(node) + ": " + KeyPath(key) + " must be true or false");
    return fallback;
  }
  return v->get();
}

std::optional<std::string> ConfigTable::OptionalString(std::string_view key) {
  const toml::node* node = Get(key);
  if (!node) return std::nullopt;
  const auto* v = node->as_string();
  if (!v) {
    doc_->AddError(Where(node) + ": " + KeyPath(key) + " must be a string");
    return std::nullopt;
  }
  return v->get();
}

std::string ConfigTable::String(std::string_view key, std::string fallback) {
  if (!Has(key)) {
    MissingKey(key);
    return fallback;
  }
  return OptionalString(key).value_or(std::move(fallback));
}

std::vector<std::string> ConfigTable::StringArray(std::string_view key, std::vector<std::string> fallback) {
  const toml::node* node = Get(key);
  if (!node) {
    MissingKey(key);
    return fallback;
  }
  const auto* arr = node->as_array();
  if (!arr || arr->empty()) {
    doc_->AddError(Where(node) + ": " + KeyPath(key) + " must be a non-empty array of strings");
    return fallback;
  }
  std::vector<std::string> out;
  for (std::size_t i = 0; i < arr->size(); ++i) {
    const auto* v = arr->get(i)->as_string();
    if (!v) {
      doc_->AddError(Where(arr->get(i)) + ": " + KeyPath(key) + "[" + std::to_string(i) + "] must be a string");
      return fallback;
    }
    out.push_back(v->get());
  }
  return out;
}

std::vector<std::int64_t> ConfigTable::IntArray(std::string_view key, std::int64_t min, std::int64_t max) {
  const toml::node* node = Get(key);
  if (!node) {
    MissingKey(key);
    return {};
  }
  const auto* arr = node->as_array();
  if (!arr) {
    doc_->AddError(Where(node) + ": " + KeyPath(key) + " must be an array of integers");
    return {};
  }
  std::vector<std::int64_t> out;
  for (std::size_t i = 0; i < arr->size(); ++i) {
    const auto* v = arr->get(i)->as_integer();
    if (!v || v->get() < min || v->get() > max) {
      doc_->AddError(Where(arr->get(i)) + ": " + KeyPath(key) + "[" + std::to_string(i) + "] must be an integer in [" +
                     std::to_string(min) + ", " + std::to_string(max) + "]");
      return {};
    }
    out.push_back(v->get());
  }
  return out;
}

bool ConfigTable::Numbers(std::string_view key, double min, double max, std::size_t n, double* out) {
  const toml::node* node = Get(key);
  if (!node) {
    MissingKey(key);
    return false;
  }
  const auto* arr = node->as_array();
  if (!arr || arr->size() != n) {
    doc_->AddError(Where(node) + ": " + KeyPath(key) + " must be an array of " + std::to_string(n) + " numbers");
    return false;
  }
  for (std::size_t i = 0; i < n; ++i) {
    const toml::node* elem = arr->get(i);
    std::optional<double> v;
    if (elem->is_floating_point() || elem->is_integer()) v = elem->value<double>();
    if (!v || !std::isfinite(*v) || *v < min || *v > max) {
      doc_->AddError(Where(elem) + ": " + KeyPath(key) + "[" + std::to_string(i) + "] must be a number in [" +
                     FormatNumber(min) + ", " + FormatNumber(max) + "]");
      return false;
    }
    out[i] = *v;
  }
  return true;
}

Eigen::Vector3d ConfigTable::Vector3(std::string_view key, double min, double max) {
  Eigen::Vector3d out = Eigen::Vector3d::Zero();
  if (!Numbers(key, min, max, 3, out.data())) return Eigen::Vector3d::Zero();
  return out;
}

Eigen::Vector2d ConfigTable::Vector2(std::string_view key, double min, double max) {
  Eigen::Vector2d out = Eigen::Vector2d::Zero();
  if (!Numbers(key, min, max, 2, out.data())) return Eigen::Vector2d::Zero();
  return out;
}

ConfigTable ConfigTable::Table(std::string_view key) {
  static const toml::table kEmpty;
  const toml::node* node = Get(key);
  if (!node || !node->is_table()) {
    doc_->AddError(Where(node) + ": " + (node ? KeyPath(key) + " must be a table" : "missing table [" + KeyPath(key) + "]"));
    ConfigTable absent(doc_, &kEmpty, KeyPath(key));
    absent.absent_ = true;  // its keys are not reported again one by one
    return absent;
  }
  return ConfigTable(doc_, node->as_table(), KeyPath(key));
}

std::vector<ConfigTable> ConfigTable::TableArray(std::string_view key) {
  std::vector<ConfigTable> out;
  const toml::node* node = Get(key);
  const toml::array* arr = node ? node->as_array() : nullptr;
  if (!arr) {
    doc_->AddError(Where(node) + ": " + (node ? KeyPath(key) + " must be an array of tables" : "missing [[" + KeyPath(key) + "]]"));
    return out;
  }
  for (std::size_t i = 0; i < arr->size(); ++i) {
    const toml::node* elem = arr->get(i);
    if (!elem->is_table()) {
      doc_->AddError(Where(elem) + ": " + KeyPath(key) + "[" + std::to_string(i) + "] must be a table");
      continue;
    }
    doc_->MarkUsed(elem);
    out.push_back(ConfigTable(doc_, elem->as_table(), KeyPath(key) + "[" + std::to_string(i) + "]"));
  }
  return out;
}

}  // namespace nomo
