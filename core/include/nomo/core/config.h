#pragma once
// Typed, validated reading of TOML config files. Every value read names its place on error
// ("config/field.toml:7:12: field.length_m = -3 is out of range [1, 200]"), unknown keys are errors,
// and all problems of a file are collected rather than stopping at the first.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "nomo/core/error.h"

namespace toml {
inline namespace v3 {
class table;
class node;
}  // namespace v3
}  // namespace toml

namespace nomo {

class ConfigDocument;

// A view of one TOML table that records which keys were read. Obtained from a ConfigDocument; it
// must not outlive it.
class ConfigTable {
 public:
  // Required values. On a missing or bad value an error is recorded and `fallback` returned, so a
  // loader can keep reading and report everything at once; the document's Finish() then fails.
  double Double(std::string_view key, double min, double max, double fallback = 0.0);
  std::int64_t Int(std::string_view key, std::int64_t min, std::int64_t max, std::int64_t fallback = 0);
  bool Bool(std::string_view key, bool fallback = false);
  std::string String(std::string_view key, std::string fallback = {});
  std::vector<std::string> StringArray(std::string_view key, std::vector<std::string> fallback = {});  // non-empty
  std::vector<std::int64_t> IntArray(std::string_view key, std::int64_t min, std::int64_t max);  // may be empty
  Eigen::Vector3d Vector3(std::string_view key, double min = -1e9, double max = 1e9);
  Eigen::Vector2d Vector2(std::string_view key, double min = -1e9, double max = 1e9);

  // Optional values: absent -> nullopt with no error; present but bad -> error.
  std::optional<double> OptionalDouble(std::string_view key, double min, double max);
  std::optional<std::string> OptionalString(std::string_view key);

  bool Has(std::string_view key) const;
  // The keys of this table in file order (for tables keyed by name, e.g. joint angles).
  std::vector<std::string> Keys() const;
  ConfigTable Table(std::string_view key);                    // required sub-table
  std::vector<ConfigTable> TableArray(std::string_view key);  // required [[array]] of tables

  // Records an error at this table's position (or at `key` if present).
  void Fail(std::string_view key, const std::string& message);
  // Where this table is, "file:line:col".
  std::string Location() const;
  const std::string& path() const { return path_; }

 private:
  friend class ConfigDocument;
  ConfigTable(ConfigDocument* doc, const toml::table* table, std::string path)
      : doc_(doc), table_(table), path_(std::move(path)) {}
  const toml::node* Get(std::string_view key);
  std::string Where(const toml::node* node) const;
  std::string KeyPath(std::string_view key) const;
  void MissingKey(std::string_view key);
  bool Numbers(std::string_view key, double min, double max, std::size_t n, double* out);

  ConfigDocument* doc_;
  const toml::table* table_;
  std::string path_;  // dotted key path of this table, empty for the root
  bool absent_ = false;  // stands in for a missing table that was already reported
};

class ConfigDocument {
 public:
  // Parses a file; a missing file or TOML syntax error is returned as an Error with the place.
  static Result<std::unique_ptr<ConfigDocument>> Load(const std::string& file);
  // Parses text (tests, command-line overrides); `name` stands in for the file name in messages.
  static Result<std::unique_ptr<ConfigDocument>> Parse(std::string_view text, const std::string& name);

  ~ConfigDocument();
  ConfigDocument(const ConfigDocument&) = delete;
  ConfigDocument& operator=(const ConfigDocument&) = delete;

  ConfigTable Root();
  const std::string& file() const { return file_; }

  // Reports every key that no ConfigTable read as unknown, then returns all recorded errors as one
  // Error (one line each), or Ok.
  Status Finish();

 private:
  friend class ConfigTable;
  ConfigDocument(std::string file, std::unique_ptr<toml::table> root);
  void MarkUsed(const toml::node* node);
  void AddError(std::string message) { errors_.push_back(std::move(message)); }

  std::string file_;
  std::unique_ptr<toml::table> root_;
  std::vector<const toml::node*> used_;
  std::vector<std::string> errors_;
};

}  // namespace nomo
