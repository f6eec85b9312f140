#include "nomo/simserver_client/sexp.h"

#include <charconv>
#include <cmath>

namespace nomo::wire {

bool Sexp::is_list() const { return valid() && parser_->nodes_[static_cast<std::size_t>(index_)].is_list; }

std::string_view Sexp::atom() const {
  if (!valid()) return {};
  const auto& n = parser_->nodes_[static_cast<std::size_t>(index_)];
  if (n.is_list) return {};
  return parser_->text_.substr(n.begin, n.length);
}

std::size_t Sexp::offset() const { return valid() ? parser_->nodes_[static_cast<std::size_t>(index_)].begin : 0; }

Sexp Sexp::first() const {
  if (!valid()) return {};
  return Sexp(parser_, parser_->nodes_[static_cast<std::size_t>(index_)].first_child);
}

Sexp Sexp::next() const {
  if (!valid()) return {};
  return Sexp(parser_, parser_->nodes_[static_cast<std::size_t>(index_)].next_sibling);
}

Sexp Sexp::child(int n) const {
  Sexp c = first();
  for (int i = 0; i < n && c.valid(); ++i) c = c.next();
  return c;
}

std::string_view Sexp::head() const {
  const Sexp f = first();
  return f.is_atom() ? f.atom() : std::string_view{};
}

namespace {

bool IsSpace(unsigned char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\0'; }
bool IsAtomChar(unsigned char c) { return c > 0x20 && c < 0x7f && c != '(' && c != ')'; }

}  // namespace

std::optional<ParseError> SexpParser::Parse(std::string_view text, const SexpOptions& options) {
  text_ = text;
  nodes_.clear();
  top_level_.clear();
  open_.clear();
  last_child_.clear();
  if (text.size() > limits_.max_message_bytes) {
    return ParseError{limits_.max_message_bytes, "message of " + std::to_string(text.size()) +
                                                     " bytes exceeds the limit of " +
                                                     std::to_string(limits_.max_message_bytes)};
  }

  // Links a new node under the innermost open list (or records nothing at the top level).
  auto attach = [this](std::int32_t idx) {
    if (open_.empty()) return;
    std::int32_t& last = last_child_.back();
    if (last < 0) {
      nodes_[static_cast<std::size_t>(open_.back())].first_child = idx;
    } else {
      nodes_[static_cast<std::size_t>(last)].next_sibling = idx;
    }
    last = idx;
  };
  auto fail = [this](std::size_t offset, std::string what) -> std::optional<ParseError> {
    return ParseError{offset, std::move(what)};
  };

  std::size_t i = 0;
  const std::size_t n = text.size();
  while (i < n) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (IsSpace(c)) {
      ++i;
    } else if (c == '(') {
      if (static_cast<int>(open_.size()) >= limits_.max_depth) {
        return fail(i, "nesting deeper than " + std::to_string(limits_.max_depth));
      }
      if (nodes_.size() >= limits_.max_nodes) return fail(i, "more than " + std::to_string(limits_.max_nodes) + " nodes");
      const auto idx = static_cast<std::int32_t>(nodes_.size());
      nodes_.push_back(Node{static_cast<std::uint32_t>(i), 0, -1, -1, true});
      attach(idx);
      open_.push_back(idx);
      last_child_.push_back(-1);
      ++i;
    } else if (c == ')') {
      if (open_.empty()) return fail(i, "unbalanced ')'");
      const std::int32_t idx = open_.back();
      open_.pop_back();
      last_child_.pop_back();
      if (open_.empty()) top_level_.push_back(idx);
      ++i;
    } else if (IsAtomChar(c)) {
      const std::size_t start = i;
      while (i < n && IsAtomChar(static_cast<unsigned char>(text[i]))) ++i;
      if (open_.empty()) {
        if (!options.allow_top_level_atoms) return fail(start, "text outside a list");
        continue;
      }
      if (nodes_.size() >= limits_.max_nodes) return fail(start, "more than " + std::to_string(limits_.max_nodes) + " nodes");
      const auto idx = static_cast<std::int32_t>(nodes_.size());
      nodes_.push_back(Node{static_cast<std::uint32_t>(start), static_cast<std::uint32_t>(i - start), -1, -1, false});
      attach(idx);
    } else {
      if (!options.skip_invalid_bytes) return fail(i, "invalid byte 0x" + std::string(1, "0123456789abcdef"[c >> 4]) +
                                                          std::string(1, "0123456789abcdef"[c & 15]));
      ++i;
    }
  }
  if (!open_.empty()) {
    return fail(nodes_[static_cast<std::size_t>(open_.front())].begin, "unbalanced '(' (message ends inside a list)");
  }
  return std::nullopt;
}

std::optional<double> ParseDouble(std::string_view atom) {
  if (atom.empty() || atom.size() > 64) return std::nullopt;
  const char* begin = atom.data();
  const char* end = begin + atom.size();
  if (*begin == '+') ++begin;  // from_chars rejects a leading '+'
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(begin, end, v);
  if (ec != std::errc() || ptr != end || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::optional<long> ParseInt(std::string_view atom) {
  if (atom.empty() || atom.size() > 20) return std::nullopt;
  long v = 0;
  const auto [ptr, ec] = std::from_chars(atom.data(), atom.data() + atom.size(), v);
  if (ec != std::errc() || ptr != atom.data() + atom.size()) return std::nullopt;
  return v;
}

}  // namespace nomo::wire
