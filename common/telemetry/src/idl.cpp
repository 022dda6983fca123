#include "hexapod/telemetry/idl.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <functional>
#include <regex>
#include <set>
#include <sstream>

namespace hexapod::telemetry::idl {

namespace {

struct Token {
  enum class Kind { Ident, Number, String, Punct, End } kind = Kind::End;
  std::string text;
  int line = 0;
};

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n/*<");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r\n*/");
  return s.substr(b, e - b + 1);
}

// Unit from a trailing comment: "unit: m" / "units: m", "[m]" anywhere, or the project's style
// "m, what it is" / "ns: what" / just "m" (a short unit-like first token).
std::string unitFromComment(const std::string& c) {
  static const std::regex keyed(R"((?:units?|Units?)\s*[:=]\s*([^\s,;)]+))");
  static const std::regex bracket(R"(\[([^\]\s][^\]]*)\])");
  static const std::regex lead(R"(^\s*([A-Za-z%][A-Za-z0-9/^*.%-]{0,11})\s*(?:[,:;]|$))");
  std::smatch m;
  if (std::regex_search(c, m, keyed)) return m[1];
  if (std::regex_search(c, m, bracket)) return m[1];
  if (std::regex_search(c, m, lead)) {
    static const std::set<std::string> not_units = {"true", "false", "none", "see", "e.g", "i.e", "per",
                                                    "the", "if", "when", "why", "how", "set", "not"};
    const std::string u = m[1];
    if (!not_units.count(u)) return u;
  }
  return {};
}

}  // namespace

class Parser {
 public:
  Parser(Registry& reg, std::string_view text, std::string file)
      : reg_(reg), text_(text), file_(std::move(file)) {
    tokenize();
  }

  void run() {
    while (peek().kind != Token::Kind::End) definition();
  }

 private:
  [[noreturn]] void error(const std::string& msg, int line = -1) const {
    throw IdlError(file_ + ":" + std::to_string(line < 0 ? peek().line : line) + ": " + msg);
  }

  void tokenize() {
    int line = 1;
    std::size_t i = 0;
    bool code_on_line = false;
    const std::size_t n = text_.size();
    while (i < n) {
      const char c = text_[i];
      if (c == '\n') {
        ++line;
        ++i;
        code_on_line = false;
        continue;
      }
      if (std::isspace(static_cast<unsigned char>(c))) {
        ++i;
        continue;
      }
      if (c == '#' && !code_on_line) {  // preprocessor line
        const std::size_t e = text_.find('\n', i);
        const std::string dir(text_.substr(i, (e == std::string::npos ? n : e) - i));
        static const std::regex inc(R"(#\s*include\s*[<"]([^>"]+)[>"])");
        std::smatch m;
        if (std::regex_search(dir, m, inc)) {
          reg_.includes_[file_].push_back(std::filesystem::path(m[1].str()).filename().string());
        }
        i = (e == std::string::npos) ? n : e;
        continue;
      }
      if (c == '/' && i + 1 < n && text_[i + 1] == '/') {
        const std::size_t e = text_.find('\n', i);
        const std::string body(text_.substr(i + 2, (e == std::string::npos ? n : e) - i - 2));
        if (code_on_line) trailing_[line] += trim(body);
        i = (e == std::string::npos) ? n : e;
        continue;
      }
      if (c == '/' && i + 1 < n && text_[i + 1] == '*') {
        const std::size_t e = text_.find("*/", i + 2);
        if (e == std::string::npos) error("unterminated comment", line);
        const std::string body(text_.substr(i + 2, e - i - 2));
        if (code_on_line) trailing_[line] += trim(body);
        line += static_cast<int>(std::count(body.begin(), body.end(), '\n'));
        i = e + 2;
        continue;
      }
      code_on_line = true;
      Token t;
      t.line = line;
      if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
        std::size_t j = i;
        while (j < n && (std::isalnum(static_cast<unsigned char>(text_[j])) || text_[j] == '_')) ++j;
        t.kind = Token::Kind::Ident;
        t.text = std::string(text_.substr(i, j - i));
        i = j;
      } else if (std::isdigit(static_cast<unsigned char>(c))) {
        std::size_t j = i;
        while (j < n && (std::isalnum(static_cast<unsigned char>(text_[j])) || text_[j] == '.')) ++j;
        t.kind = Token::Kind::Number;
        t.text = std::string(text_.substr(i, j - i));
        i = j;
      } else if (c == '"') {
        std::size_t j = i + 1;
        while (j < n && text_[j] != '"') j += (text_[j] == '\\') ? 2 : 1;
        t.kind = Token::Kind::String;
        t.text = std::string(text_.substr(i + 1, j - i - 1));
        i = j + 1;
      } else if (c == ':' && i + 1 < n && text_[i + 1] == ':') {
        t.kind = Token::Kind::Punct;
        t.text = "::";
        i += 2;
      } else {
        t.kind = Token::Kind::Punct;
        t.text = std::string(1, c);
        ++i;
      }
      tokens_.push_back(std::move(t));
    }
    Token end;
    end.line = line;
    tokens_.push_back(end);
  }

  const Token& peek(std::size_t k = 0) const { return tokens_[std::min(pos_ + k, tokens_.size() - 1)]; }
  Token take() {
    Token t = peek();
    if (pos_ < tokens_.size() - 1) ++pos_;
    return t;
  }
  bool accept(const std::string& s) {
    if (peek().kind != Token::Kind::End && peek().text == s && peek().kind != Token::Kind::String) {
      take();
      return true;
    }
    return false;
  }
  void expect(const std::string& s) {
    if (!accept(s)) error("expected '" + s + "' but found '" + peek().text + "'");
  }
  std::string ident() {
    if (peek().kind != Token::Kind::Ident) error("expected a name but found '" + peek().text + "'");
    return take().text;
  }

  std::string scopePrefix() const {
    std::string s;
    for (const auto& m : scope_) s += m + "::";
    return s;
  }

  // Annotations before a definition or member; returns @unit text and whether @key was seen.
  void annotations(std::string& unit, bool& key) {
    while (accept("@")) {
      std::string name = ident();
      while (accept("::")) name = ident();
      if (name == "key") key = true;
      if (accept("(")) {
        int depth = 1;
        std::string first_string;
        while (depth > 0) {
          if (peek().kind == Token::Kind::End) error("unterminated annotation");
          Token t = take();
          if (t.kind == Token::Kind::String && first_string.empty()) first_string = t.text;
          if (t.kind == Token::Kind::Punct && t.text == "(") ++depth;
          if (t.kind == Token::Kind::Punct && t.text == ")") --depth;
          if (name == "key" && t.kind == Token::Kind::Ident && t.text == "FALSE") key = false;
        }
        if (name == "unit") unit = first_string;
      }
    }
  }

  void definition() {
    std::string unit;
    bool key = false;
    annotations(unit, key);
    const Token t = peek();
    if (t.kind != Token::Kind::Ident) error("unexpected '" + t.text + "'");
    if (t.text == "module") {
      take();
      scope_.push_back(ident());
      expect("{");
      while (!accept("}")) {
        if (peek().kind == Token::Kind::End) error("missing '}' of module " + scope_.back());
        definition();
      }
      accept(";");
      scope_.pop_back();
    } else if (t.text == "struct") {
      take();
      structDef();
    } else if (t.text == "enum") {
      take();
      enumDef();
    } else if (t.text == "typedef") {
      take();
      TypePtr base = typeSpec();
      do {
        const std::string name = ident();
        TypePtr ty = arrayDims(base);
        reg_.types_[scopePrefix() + name] = ty;
      } while (accept(","));
      expect(";");
    } else if (t.text == "const") {
      take();
      typeSpec();
      const std::string name = ident();
      expect("=");
      const std::int64_t v = constExpr();
      expect(";");
      reg_.constants_[scopePrefix() + name] = v;
    } else {
      error("unsupported IDL construct '" + t.text + "'");
    }
  }

  std::int64_t constPrimary() {
    if (accept("(")) {
      const std::int64_t v = constExpr();
      expect(")");
      return v;
    }
    if (accept("-")) return -constPrimary();
    if (peek().kind == Token::Kind::Number) {
      const Token t = take();
      try {
        return std::stoll(t.text, nullptr, 0);
      } catch (const std::exception&) {
        error("not an integer constant: " + t.text, t.line);
      }
    }
    const int line = peek().line;
    const std::string name = scopedName();
    const auto* v = lookup(reg_.constants_, name);
    if (v == nullptr) error("unknown constant '" + name + "'", line);
    return *v;
  }
  std::int64_t constTerm() {
    std::int64_t v = constPrimary();
    while (true) {
      if (accept("*")) v *= constPrimary();
      else if (accept("/")) v /= std::max<std::int64_t>(1, constPrimary());
      else return v;
    }
  }
  std::int64_t constExpr() {
    std::int64_t v = constTerm();
    while (true) {
      if (accept("+")) v += constTerm();
      else if (accept("-")) v -= constTerm();
      else return v;
    }
  }

  std::string scopedName() {
    std::string name;
    if (accept("::")) name = "::";
    name += ident();
    while (accept("::")) name += "::" + ident();
    return name;
  }

  // Looks a name up from the current scope outwards.
  template <class Map>
  const typename Map::mapped_type* lookup(const Map& map, const std::string& name) const {
    if (name.rfind("::", 0) == 0) {
      auto it = map.find(name.substr(2));
      return it == map.end() ? nullptr : &it->second;
    }
    for (std::size_t depth = scope_.size() + 1; depth-- > 0;) {
      std::string prefix;
      for (std::size_t k = 0; k < depth; ++k) prefix += scope_[k] + "::";
      auto it = map.find(prefix + name);
      if (it != map.end()) return &it->second;
    }
    return nullptr;
  }

  static TypePtr prim(Prim p) {
    auto t = std::make_shared<Type>();
    t->kind = Type::Kind::Primitive;
    t->prim = p;
    return t;
  }

  TypePtr typeSpec() {
    const Token t = peek();
    if (t.kind != Token::Kind::Ident && !(t.kind == Token::Kind::Punct && t.text == "::")) {
      error("expected a type but found '" + t.text + "'");
    }
    static const std::map<std::string, Prim> simple = {
        {"boolean", Prim::Bool}, {"char", Prim::Char},     {"octet", Prim::Octet},
        {"int8", Prim::Int8},    {"uint8", Prim::UInt8},   {"int16", Prim::Int16},
        {"uint16", Prim::UInt16}, {"int32", Prim::Int32},  {"uint32", Prim::UInt32},
        {"int64", Prim::Int64},  {"uint64", Prim::UInt64}, {"float", Prim::Float},
        {"double", Prim::Double}, {"short", Prim::Int16}};
    if (auto it = simple.find(t.text); it != simple.end()) {
      take();
      return prim(it->second);
    }
    if (t.text == "long") {
      take();
      if (accept("long")) return prim(Prim::Int64);
      if (peek().text == "double") error("long double is not supported");
      return prim(Prim::Int32);
    }
    if (t.text == "unsigned") {
      take();
      if (accept("short")) return prim(Prim::UInt16);
      expect("long");
      if (accept("long")) return prim(Prim::UInt64);
      return prim(Prim::UInt32);
    }
    if (t.text == "string") {
      take();
      auto s = std::make_shared<Type>();
      s->kind = Type::Kind::String;
      if (accept("<")) {
        s->bound = static_cast<std::uint32_t>(constExpr());
        expect(">");
      }
      return s;
    }
    if (t.text == "sequence") {
      take();
      expect("<");
      auto s = std::make_shared<Type>();
      s->kind = Type::Kind::Sequence;
      s->element = typeSpec();
      if (accept(",")) s->bound = static_cast<std::uint32_t>(constExpr());
      expect(">");
      return s;
    }
    if (t.text == "wstring" || t.text == "wchar" || t.text == "any" || t.text == "fixed" ||
        t.text == "map") {
      error("IDL type '" + t.text + "' is not supported by the recorder's decoder");
    }
    const int line = peek().line;
    const std::string name = scopedName();
    const TypePtr* found = lookup(reg_.types_, name);
    if (found == nullptr) error("unknown type '" + name + "'", line);
    return *found;
  }

  TypePtr arrayDims(TypePtr base) {
    std::vector<std::uint32_t> dims;
    while (accept("[")) {
      const std::int64_t d = constExpr();
      if (d <= 0) error("array dimension must be positive");
      dims.push_back(static_cast<std::uint32_t>(d));
      expect("]");
    }
    if (dims.empty()) return base;
    auto a = std::make_shared<Type>();
    a->kind = Type::Kind::Array;
    a->dims = std::move(dims);
    a->element = std::move(base);
    return a;
  }

  void structDef() {
    const std::string name = ident();
    const std::string full = scopePrefix() + name;
    if (accept(";")) return;  // forward declaration
    auto def = std::make_shared<StructDef>();
    def->name = full;
    def->file = file_;
    if (accept(":")) {
      const int line = peek().line;
      const std::string base = scopedName();
      const TypePtr* b = lookup(reg_.types_, base);
      if (b == nullptr || (*b)->kind != Type::Kind::Struct) error("unknown base struct '" + base + "'", line);
      def->base = (*b)->struct_def;
    }
    expect("{");
    while (!accept("}")) {
      if (peek().kind == Token::Kind::End) error("missing '}' of struct " + full);
      std::string unit;
      bool key = false;
      annotations(unit, key);
      TypePtr base = typeSpec();
      const std::size_t first = def->fields.size();
      do {
        Field f;
        f.name = ident();
        f.type = arrayDims(base);
        f.key = key;
        f.unit = unit;
        def->fields.push_back(std::move(f));
      } while (accept(","));
      const int line = peek().line;
      expect(";");
      // The trailing comment of the member's line gives its unit when @unit did not.
      if (auto it = trailing_.find(line); it != trailing_.end()) {
        const std::string u = unitFromComment(it->second);
        for (std::size_t k = first; k < def->fields.size(); ++k) {
          def->fields[k].comment = it->second;
          // Units belong to numbers: not to nested structs (their own fields carry units).
          const Type* leaf = def->fields[k].type.get();
          while (leaf->element) leaf = leaf->element.get();
          if (def->fields[k].unit.empty() && leaf->kind != Type::Kind::Struct) def->fields[k].unit = u;
        }
      }
    }
    accept(";");
    auto t = std::make_shared<Type>();
    t->kind = Type::Kind::Struct;
    t->struct_def = def;
    reg_.types_[full] = t;
    reg_.defined_in_[full] = file_;
  }

  void enumDef() {
    const std::string name = ident();
    auto def = std::make_shared<EnumDef>();
    def->name = scopePrefix() + name;
    expect("{");
    std::int64_t next = 0;
    while (!accept("}")) {
      std::string unit;
      bool key = false;
      // @value(n) sets the enumerator's value.
      std::int64_t value = next;
      while (peek().text == "@") {
        take();
        const std::string an = ident();
        if (accept("(")) {
          if (an == "value") value = constExpr();
          else
            while (!accept(")")) take();
          if (an == "value") expect(")");
        }
      }
      (void)unit;
      (void)key;
      const std::string e = ident();
      def->values.emplace_back(e, value);
      reg_.constants_[scopePrefix() + e] = value;
      next = value + 1;
      if (!accept(",")) {
        expect("}");
        break;
      }
    }
    accept(";");
    auto t = std::make_shared<Type>();
    t->kind = Type::Kind::Enum;
    t->enum_def = def;
    reg_.types_[def->name] = t;
  }

  Registry& reg_;
  std::string_view text_;
  std::string file_;
  std::vector<Token> tokens_;
  std::size_t pos_ = 0;
  std::vector<std::string> scope_;
  std::map<int, std::string> trailing_;
};

void Registry::parse(std::string_view text, const std::string& file_name) {
  sources_[file_name] = std::string(text);
  Parser p(*this, sources_[file_name], file_name);
  p.run();
}

void Registry::parseFile(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  std::vector<fs::path> files;
  if (fs::is_directory(path, ec)) {
    for (const auto& e : fs::directory_iterator(path, ec)) {
      if (e.path().extension() == ".idl") files.push_back(e.path());
    }
    std::sort(files.begin(), files.end());
  } else {
    files.emplace_back(path);
  }
  auto read = [](const fs::path& p) {
    std::ifstream in(p);
    if (!in) throw IdlError(p.string() + ": cannot read");
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  };
  // Parse included files first (by file name, within the same set).
  std::map<std::string, fs::path> by_name;
  for (const auto& f : files) by_name[f.filename().string()] = f;
  std::set<std::string> done;
  std::function<void(const std::string&, int)> visit = [&](const std::string& name, int depth) {
    if (done.count(name) || depth > 32) return;
    done.insert(name);
    const std::string text = read(by_name.at(name));
    static const std::regex inc(R"(#\s*include\s*[<"]([^>"]+)[>"])");
    for (std::sregex_iterator it(text.begin(), text.end(), inc), end; it != end; ++it) {
      const std::string dep = fs::path((*it)[1].str()).filename().string();
      if (by_name.count(dep)) visit(dep, depth + 1);
    }
    parse(text, name);
  };
  for (const auto& [name, p] : by_name) visit(name, 0);
}

std::shared_ptr<const StructDef> Registry::findStruct(const std::string& scoped_name) const {
  std::string n = scoped_name;
  if (n.rfind("::", 0) == 0) n = n.substr(2);
  auto it = types_.find(n);
  if (it == types_.end() || it->second->kind != Type::Kind::Struct) return nullptr;
  return it->second->struct_def;
}

std::vector<std::string> Registry::structNames() const {
  std::vector<std::string> out;
  for (const auto& [name, t] : types_) {
    if (t->kind == Type::Kind::Struct) out.push_back(name);
  }
  return out;
}

std::string Registry::sourceFor(const std::string& struct_name) const {
  auto d = defined_in_.find(struct_name);
  if (d == defined_in_.end()) return {};
  // The defining file and, first, everything it includes (depth first, each once).
  std::vector<std::string> order;
  std::set<std::string> seen;
  std::function<void(const std::string&)> visit = [&](const std::string& f) {
    if (seen.count(f)) return;
    seen.insert(f);
    if (auto it = includes_.find(f); it != includes_.end()) {
      for (const auto& inc : it->second) visit(inc);
    }
    if (sources_.count(f)) order.push_back(f);
  };
  visit(d->second);
  std::string out;
  for (const auto& f : order) {
    out += "// ---- file: " + f + "\n";
    out += sources_.at(f);
    if (!out.empty() && out.back() != '\n') out += '\n';
  }
  return out;
}

}  // namespace hexapod::telemetry::idl
