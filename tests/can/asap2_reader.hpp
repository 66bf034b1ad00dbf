#pragma once
#include <cstdint>
#include <string>
#include <vector>
// A small reader of ASAM MCD-2 MC (ASAP2, "A2L") files for the A2L test: a tokenizer (comments,
// strings, numbers, identifiers, /begin and /end) and a recursive-descent parser of the block
// structure
//
//     file  := item*
//     item  := block | token
//     block := "/begin" KEYWORD item* "/end" KEYWORD      (the two keywords must agree)
//
// Each block keeps its items in order. What the items mean (CHARACTERISTIC's nine fixed
// parameters and its optional keywords, PROTOCOL_LAYER's ten, ...) is the reader's second layer:
// `Asap2Fields` walks a block's tokens with a schema and fails on anything it does not expect.
// Errors throw std::runtime_error naming the line.
namespace rths::test {

struct Asap2Token {
  enum class Kind { identifier, number, string };
  Kind kind;
  std::string text;  // strings without their quotes
  int line;
};

struct Asap2Block;

struct Asap2Item {
  bool is_block = false;
  Asap2Token token{};
  std::vector<Asap2Block> block;  // exactly one element when is_block
};

struct Asap2Block {
  std::string keyword;
  int line = 0;
  std::vector<Asap2Item> items;

  // Nested blocks with this keyword, in order.
  std::vector<const Asap2Block*> blocks(const std::string& keyword) const;
  // The one nested block with this keyword; throws if there is none or more than one.
  const Asap2Block& block(const std::string& keyword) const;
  // The block's own tokens (not those of nested blocks), in order.
  std::vector<Asap2Token> tokens() const;
};

// The whole file as a block with an empty keyword (top-level items are its items).
Asap2Block parse_asap2(const std::string& text);

// The numeric value of an ASAP2 number token (decimal, 0x hex, or floating point).
double asap2_number(const Asap2Token& token);
std::uint64_t asap2_integer(const Asap2Token& token);

// A block's tokens read by a schema: `fixed` leading tokens, then optional keywords each with a
// known number of arguments. A keyword not in the schema, or too few tokens, throws.
class Asap2Fields {
 public:
  struct Keyword {
    const char* name;
    int arguments;
  };
  Asap2Fields(const Asap2Block& block, int fixed, const std::vector<Keyword>& keywords);

  const Asap2Token& fixed(int index) const { return fixed_.at(std::size_t(index)); }
  bool has(const std::string& keyword) const;
  // Arguments of the keyword's occurrences (a keyword may repeat, e.g. OPTIONAL_CMD).
  std::vector<std::vector<Asap2Token>> all(const std::string& keyword) const;
  // Arguments of the one occurrence; throws if absent or repeated.
  const std::vector<Asap2Token>& one(const std::string& keyword) const;

 private:
  std::string where_;
  std::vector<Asap2Token> fixed_;
  std::vector<std::pair<std::string, std::vector<Asap2Token>>> keywords_;
};

}  // namespace rths::test
