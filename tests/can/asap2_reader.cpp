#include "tests/can/asap2_reader.hpp"

#include <cctype>
#include <cstdlib>
#include <stdexcept>

namespace rths::test {
namespace {

struct Lexeme {
  enum class Kind { begin, end, token, end_of_file };
  Kind kind;
  Asap2Token token;
};

class Tokenizer {
 public:
  explicit Tokenizer(const std::string& text) : text_(text) {}

  Lexeme next() {
    skip_space_and_comments();
    if (at_ >= text_.size()) return {Lexeme::Kind::end_of_file, {Asap2Token::Kind::identifier, "", line_}};
    const char c = text_[at_];
    if (c == '"') return {Lexeme::Kind::token, string()};
    if (c == '/') {
      const std::string word = identifier_after_slash();
      if (word == "begin") return {Lexeme::Kind::begin, {Asap2Token::Kind::identifier, word, line_}};
      if (word == "end") return {Lexeme::Kind::end, {Asap2Token::Kind::identifier, word, line_}};
      fail("'/" + word + "' is neither /begin nor /end");
    }
    if (std::isdigit(static_cast<unsigned char>(c)) || c == '-' || c == '+' || c == '.') return {Lexeme::Kind::token, number()};
    if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') return {Lexeme::Kind::token, identifier()};
    fail(std::string("unexpected character '") + c + "'");
  }

  [[noreturn]] void fail(const std::string& why) const {
    throw std::runtime_error("A2L line " + std::to_string(line_) + ": " + why);
  }

 private:
  void skip_space_and_comments() {
    while (at_ < text_.size()) {
      const char c = text_[at_];
      if (c == '\n') {
        ++line_;
        ++at_;
      } else if (std::isspace(static_cast<unsigned char>(c))) {
        ++at_;
      } else if (text_.compare(at_, 2, "/*") == 0) {
        const std::size_t close = text_.find("*/", at_ + 2);
        if (close == std::string::npos) fail("comment not closed");
        for (std::size_t i = at_; i < close; ++i) line_ += text_[i] == '\n';
        at_ = close + 2;
      } else if (text_.compare(at_, 2, "//") == 0) {
        while (at_ < text_.size() && text_[at_] != '\n') ++at_;
      } else {
        return;
      }
    }
  }

  Asap2Token string() {
    const int line = line_;
    std::string value;
    for (++at_;; ++at_) {
      if (at_ >= text_.size()) fail("string not closed");
      const char c = text_[at_];
      if (c == '\\' && at_ + 1 < text_.size()) {
        value += text_[++at_];
      } else if (c == '"' && at_ + 1 < text_.size() && text_[at_ + 1] == '"') {
        value += '"';  // "" inside a string is a quote
        ++at_;
      } else if (c == '"') {
        ++at_;
        return {Asap2Token::Kind::string, value, line};
      } else {
        if (c == '\n') ++line_;
        value += c;
      }
    }
  }

  std::string identifier_after_slash() {
    std::size_t end = at_ + 1;
    while (end < text_.size() && std::isalpha(static_cast<unsigned char>(text_[end]))) ++end;
    std::string word = text_.substr(at_ + 1, end - at_ - 1);
    at_ = end;
    return word;
  }

  Asap2Token number() {
    std::size_t end = at_;
    while (end < text_.size() && (std::isalnum(static_cast<unsigned char>(text_[end])) || text_[end] == '.' ||
                                  text_[end] == '-' || text_[end] == '+'))
      ++end;
    Asap2Token token{Asap2Token::Kind::number, text_.substr(at_, end - at_), line_};
    at_ = end;
    asap2_number(token);  // checks the form
    return token;
  }

  Asap2Token identifier() {
    std::size_t end = at_;
    while (end < text_.size() &&
           (std::isalnum(static_cast<unsigned char>(text_[end])) || text_[end] == '_' || text_[end] == '.' ||
            text_[end] == '[' || text_[end] == ']'))
      ++end;
    Asap2Token token{Asap2Token::Kind::identifier, text_.substr(at_, end - at_), line_};
    at_ = end;
    return token;
  }

  const std::string& text_;
  std::size_t at_ = 0;
  int line_ = 1;
};

// block := "/begin" KEYWORD item* "/end" KEYWORD; the "/begin" has been read.
Asap2Block parse_block(Tokenizer& tokenizer, int line) {
  Asap2Block block;
  block.line = line;
  const Lexeme keyword = tokenizer.next();
  if (keyword.kind != Lexeme::Kind::token || keyword.token.kind != Asap2Token::Kind::identifier)
    tokenizer.fail("/begin must be followed by a keyword");
  block.keyword = keyword.token.text;
  for (;;) {
    const Lexeme lexeme = tokenizer.next();
    switch (lexeme.kind) {
      case Lexeme::Kind::end_of_file: tokenizer.fail("/begin " + block.keyword + " (line " + std::to_string(line) + ") not closed");
      case Lexeme::Kind::begin: {
        Asap2Item item;
        item.is_block = true;
        item.block.push_back(parse_block(tokenizer, lexeme.token.line));
        block.items.push_back(std::move(item));
        break;
      }
      case Lexeme::Kind::end: {
        const Lexeme closing = tokenizer.next();
        if (closing.kind != Lexeme::Kind::token || closing.token.text != block.keyword)
          tokenizer.fail("/end " + closing.token.text + " closes /begin " + block.keyword + " of line " + std::to_string(line));
        return block;
      }
      case Lexeme::Kind::token: {
        Asap2Item item;
        item.token = lexeme.token;
        block.items.push_back(std::move(item));
        break;
      }
    }
  }
}

}  // namespace

std::vector<const Asap2Block*> Asap2Block::blocks(const std::string& name) const {
  std::vector<const Asap2Block*> found;
  for (const Asap2Item& item : items)
    if (item.is_block && item.block[0].keyword == name) found.push_back(&item.block[0]);
  return found;
}

const Asap2Block& Asap2Block::block(const std::string& name) const {
  const std::vector<const Asap2Block*> found = blocks(name);
  if (found.size() != 1)
    throw std::runtime_error("A2L line " + std::to_string(line) + ": " + (keyword.empty() ? "the file" : keyword) + " has " +
                             std::to_string(found.size()) + " " + name + " blocks, expected one");
  return *found[0];
}

std::vector<Asap2Token> Asap2Block::tokens() const {
  std::vector<Asap2Token> found;
  for (const Asap2Item& item : items)
    if (!item.is_block) found.push_back(item.token);
  return found;
}

Asap2Block parse_asap2(const std::string& text) {
  Tokenizer tokenizer(text);
  Asap2Block file;
  for (;;) {
    const Lexeme lexeme = tokenizer.next();
    if (lexeme.kind == Lexeme::Kind::end_of_file) return file;
    if (lexeme.kind == Lexeme::Kind::end) tokenizer.fail("/end without /begin");
    Asap2Item item;
    if (lexeme.kind == Lexeme::Kind::begin) {
      item.is_block = true;
      item.block.push_back(parse_block(tokenizer, lexeme.token.line));
    } else {
      item.token = lexeme.token;
    }
    file.items.push_back(std::move(item));
  }
}

double asap2_number(const Asap2Token& token) {
  const std::string& text = token.text;
  char* end = nullptr;
  const bool hex = text.size() > 2 && text[0] == '0' && (text[1] == 'x' || text[1] == 'X');
  const double value = hex ? double(std::strtoull(text.c_str() + 2, &end, 16)) : std::strtod(text.c_str(), &end);
  if (token.kind != Asap2Token::Kind::number || end == text.c_str() || *end != '\0')
    throw std::runtime_error("A2L line " + std::to_string(token.line) + ": '" + text + "' is not a number");
  return value;
}

std::uint64_t asap2_integer(const Asap2Token& token) {
  const double value = asap2_number(token);
  if (value < 0 || value != double(std::uint64_t(value)))
    throw std::runtime_error("A2L line " + std::to_string(token.line) + ": '" + token.text + "' is not a whole number >= 0");
  return std::uint64_t(value);
}

Asap2Fields::Asap2Fields(const Asap2Block& block, int fixed, const std::vector<Keyword>& keywords)
    : where_("A2L line " + std::to_string(block.line) + ": " + block.keyword) {
  const std::vector<Asap2Token> tokens = block.tokens();
  if (int(tokens.size()) < fixed)
    throw std::runtime_error(where_ + " has " + std::to_string(tokens.size()) + " parameters, expected at least " +
                             std::to_string(fixed));
  fixed_.assign(tokens.begin(), tokens.begin() + fixed);
  for (std::size_t i = std::size_t(fixed); i < tokens.size();) {
    const Asap2Token& name = tokens[i];
    const Keyword* keyword = nullptr;
    for (const Keyword& k : keywords)
      if (name.kind == Asap2Token::Kind::identifier && name.text == k.name) keyword = &k;
    if (keyword == nullptr)
      throw std::runtime_error(where_ + ": unexpected '" + name.text + "' at line " + std::to_string(name.line));
    if (i + 1 + std::size_t(keyword->arguments) > tokens.size())
      throw std::runtime_error(where_ + ": " + name.text + " needs " + std::to_string(keyword->arguments) + " arguments");
    keywords_.emplace_back(name.text, std::vector<Asap2Token>(tokens.begin() + long(i) + 1,
                                                               tokens.begin() + long(i) + 1 + keyword->arguments));
    i += 1 + std::size_t(keyword->arguments);
  }
}

bool Asap2Fields::has(const std::string& keyword) const { return !all(keyword).empty(); }

std::vector<std::vector<Asap2Token>> Asap2Fields::all(const std::string& keyword) const {
  std::vector<std::vector<Asap2Token>> found;
  for (const auto& [name, arguments] : keywords_)
    if (name == keyword) found.push_back(arguments);
  return found;
}

const std::vector<Asap2Token>& Asap2Fields::one(const std::string& keyword) const {
  const std::vector<Asap2Token>* found = nullptr;
  int count = 0;
  for (const auto& [name, arguments] : keywords_)
    if (name == keyword) {
      found = &arguments;
      ++count;
    }
  if (count != 1) throw std::runtime_error(where_ + ": " + keyword + " appears " + std::to_string(count) + " times, expected once");
  return *found;
}

}  // namespace rths::test
