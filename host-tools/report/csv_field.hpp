#pragma once
#include <string>
// One field of a CSV file as RFC 4180 writes it: as it is when it holds no comma, double quote
// or line break, otherwise in double quotes with each double quote doubled. A sweep's labels and
// reasons are free text ("k = 1,5", "grows \"x2\""), and an unquoted comma shifts the columns.
namespace rths::host {

inline std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

}  // namespace rths::host
