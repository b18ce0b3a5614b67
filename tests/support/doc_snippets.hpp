#pragma once
// Code snippets shared by a document and a test file, so that the document shows exactly the code
// the test compiles and runs. In the test file a snippet lies between "// BEGIN SNIPPET name" and
// "// END SNIPPET name" comment lines; in the document it is the ```cpp block that follows
// "<!-- snippet: name -->".

#include <fstream>
#include <map>
#include <sstream>
#include <string>

namespace wbik_test {

inline std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The snippets of a test file by name, their bodies unindented by two spaces (a test body's).
/// Lines holding a quote are never markers: they are code that mentions one.
inline std::map<std::string, std::string> sourceSnippets(const std::string& path) {
  std::map<std::string, std::string> snippets;
  std::istringstream in(readFile(path));
  std::string line, name, body;
  const std::string begin = "// BEGIN SNIPPET ", end = "// END SNIPPET ";
  while (std::getline(in, line)) {
    const std::size_t first = line.find_first_not_of(' ');
    const std::string text = first == std::string::npos ? "" : line.substr(first);
    const bool marker_line = text.find('"') == std::string::npos;
    if (marker_line && text.rfind(begin, 0) == 0) {
      name = text.substr(begin.size());
      body.clear();
    } else if (marker_line && text.rfind(end, 0) == 0) {
      snippets[name] = body;
      name.clear();
    } else if (!name.empty()) {
      body += (line.size() >= 2 ? line.substr(2) : std::string()) + "\n";
    }
  }
  return snippets;
}

/// The ```cpp blocks of a Markdown document that follow "<!-- snippet: name -->", by name.
inline std::map<std::string, std::string> documentSnippets(const std::string& path) {
  std::map<std::string, std::string> snippets;
  std::istringstream in(readFile(path));
  std::string line, name, body;
  bool inside = false;
  const std::string marker = "<!-- snippet: ";
  while (std::getline(in, line)) {
    if (line.rfind(marker, 0) == 0) {
      name = line.substr(marker.size(), line.find(" -->") - marker.size());
    } else if (!name.empty() && !inside && line == "```cpp") {
      inside = true;
      body.clear();
    } else if (inside && line == "```") {
      snippets[name] = body;
      inside = false;
      name.clear();
    } else if (inside) {
      body += line + "\n";
    }
  }
  return snippets;
}

}  // namespace wbik_test
