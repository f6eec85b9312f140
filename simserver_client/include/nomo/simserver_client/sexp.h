#pragma once
// S-expression parser for the rcssserver3d wire format. One parser instance is reused for every
// message: nodes live in a vector whose capacity is kept, atoms are views into the input, so parsing
// does no heap allocation per token once warmed up. It never reads outside the input and enforces a
// size, depth and node limit; errors carry the byte offset.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace nomo::wire {

struct SexpLimits {
  std::size_t max_message_bytes = 1u << 20;  // 1 MiB
  int max_depth = 32;                        // the deepest real message (monitor scene graph) is < 20
  std::size_t max_nodes = 1u << 20;
};

struct ParseError {
  std::size_t offset = 0;  // byte offset into the message
  std::string what;
  std::string ToString() const { return "byte " + std::to_string(offset) + ": " + what; }
};

class SexpParser;

// A node of the last parse: an atom (text) or a list (children). Cheap to copy.
class Sexp {
 public:
  Sexp() = default;  // an invalid node
  bool valid() const { return parser_ != nullptr && index_ >= 0; }
  bool is_list() const;
  bool is_atom() const { return valid() && !is_list(); }
  std::string_view atom() const;  // empty for lists
  std::size_t offset() const;     // byte offset of the node in the message

  Sexp first() const;  // first child of a list (invalid if empty or an atom)
  Sexp next() const;   // next sibling (invalid at the end)
  // The n-th child (0-based), invalid if absent.
  Sexp child(int n) const;
  // First atom child of a list: the predicate name of `(name ...)`.
  std::string_view head() const;

 private:
  friend class SexpParser;
  Sexp(const SexpParser* parser, std::int32_t index) : parser_(parser), index_(index) {}
  const SexpParser* parser_ = nullptr;
  std::int32_t index_ = -1;
};

struct SexpOptions {
  // Text outside lists at the top level: the server ignores it (lenient); our client reports it.
  bool allow_top_level_atoms = false;
  // Bytes outside printable ASCII: the server skips them (lenient); our client reports them.
  bool skip_invalid_bytes = false;
};

class SexpParser {
 public:
  explicit SexpParser(SexpLimits limits = {}) : limits_(limits) {}

  // Parses a whole message. On error the top-level lists completed before the error stay available
  // through top_level() (the server processes those, as rcssserver3d does) and the error is returned.
  std::optional<ParseError> Parse(std::string_view text, const SexpOptions& options = {});

  // The complete top-level lists of the last parse, in order.
  const std::vector<std::int32_t>& top_level_indices() const { return top_level_; }
  std::size_t top_level_count() const { return top_level_.size(); }
  Sexp top_level(std::size_t i) const { return Sexp(this, top_level_[i]); }
  const SexpLimits& limits() const { return limits_; }

 private:
  friend class Sexp;
  struct Node {
    std::uint32_t begin = 0;   // byte offset
    std::uint32_t length = 0;  // atom length (0 for lists)
    std::int32_t first_child = -1;
    std::int32_t next_sibling = -1;
    bool is_list = false;
  };

  SexpLimits limits_;
  std::string_view text_;
  std::vector<Node> nodes_;
  std::vector<std::int32_t> top_level_;
  std::vector<std::int32_t> open_;       // stack of open lists
  std::vector<std::int32_t> last_child_; // last child of each open list
};

// Strict number parsing for wire values: the whole atom must be a finite decimal number.
std::optional<double> ParseDouble(std::string_view atom);
std::optional<long> ParseInt(std::string_view atom);

}  // namespace nomo::wire
