#include "isa/diagnostics.h"
#include "isa/files.h"

#include <fstream>
#include <sstream>

namespace mpsim {

SourceFile::SourceFile(std::string path, std::string text) : path_(std::move(path)), text_(std::move(text)) {
  line_starts_.push_back(0);
  for (size_t i = 0; i < text_.size(); ++i)
    if (text_[i] == '\n' && i + 1 < text_.size()) line_starts_.push_back(i + 1);
}

SourceFile SourceFile::read(const std::string& path) {
  // 64 MB: a hundred times the largest program written for the machine; beyond it, not a source.
  std::vector<unsigned char> bytes = read_file_bounded(path, uint64_t{64} << 20, "source file");
  return SourceFile(path, std::string(bytes.begin(), bytes.end()));
}

std::string_view SourceFile::line(uint32_t line) const {
  if (line == 0 || line > line_starts_.size()) return {};
  size_t start = line_starts_[line - 1];
  size_t end = text_.find('\n', start);
  if (end == std::string::npos) end = text_.size();
  if (end > start && text_[end - 1] == '\r') --end;
  return std::string_view(text_).substr(start, end - start);
}

const std::string& SourceFile::origin_path(uint32_t line) const {
  if (line == 0 || line > origins_.lines.size()) return path_;
  return origins_.files[origins_.lines[line - 1].file];
}

uint32_t SourceFile::origin_line(uint32_t line) const {
  if (line == 0 || line > origins_.lines.size()) return line;
  return origins_.lines[line - 1].line;
}

std::string LineOrigins::include_chain(uint32_t file) const {
  std::string s;
  std::vector<bool> seen(included_from.size(), false);  // a file that includes itself ends the chain
  for (int32_t f = int32_t(file); f >= 0 && size_t(f) < included_from.size() && !seen[size_t(f)];) {
    seen[size_t(f)] = true;
    const Inclusion& inc = included_from[size_t(f)];
    if (inc.parent < 0) break;
    s += "In file included from " + files[size_t(inc.parent)] + ":" + std::to_string(inc.line) + ":\n";
    f = inc.parent;
  }
  return s;
}

std::string SourceFile::include_context(uint32_t line) const {
  if (line == 0 || line > origins_.lines.size()) return "";
  return origins_.include_chain(origins_.lines[line - 1].file);
}

std::string Diagnostic::format() const {
  static const char* names[] = {"error", "warning", "note"};
  std::ostringstream o;
  o << context << path;
  if (line) o << ":" << line << ":" << col;
  o << ": " << names[severity] << ": " << message << "\n";
  if (line && !source_line.empty()) {
    std::string num = std::to_string(line);
    o << " " << num << " | " << source_line << "\n";
    o << " " << std::string(num.size(), ' ') << " | ";
    // Keep tabs so that the caret lines up under tabbed source.
    for (uint32_t i = 1; i < col && i - 1 < source_line.size(); ++i) o << (source_line[i - 1] == '\t' ? '\t' : ' ');
    o << "^\n";
  }
  return o.str();
}

namespace {
// A message at a line of `f`, named by the line's origin when `f` was preprocessed.
Diagnostic at(Diagnostic::Severity sev, const SourceFile& f, uint32_t line, uint32_t col, std::string msg) {
  Diagnostic d{sev, f.origin_path(line), f.origin_line(line), col, std::move(msg), std::string(f.line(line)), f.include_context(line)};
  return d;
}
}  // namespace

void Diagnostics::error(const SourceFile& f, uint32_t line, uint32_t col, std::string msg) {
  add(at(Diagnostic::Error, f, line, col, std::move(msg)));
}

void Diagnostics::warning(const SourceFile& f, uint32_t line, uint32_t col, std::string msg) {
  add(at(Diagnostic::Warning, f, line, col, std::move(msg)));
}

void Diagnostics::error(std::string path, std::string msg) {
  add({Diagnostic::Error, std::move(path), 0, 0, std::move(msg), "", ""});
}

std::string Diagnostics::format() const {
  std::string s;
  for (const auto& d : all_) s += d.format();
  return s;
}

}  // namespace mpsim
