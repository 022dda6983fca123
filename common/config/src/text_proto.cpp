#include "hexapod/config/text_proto.hpp"

#include <google/protobuf/descriptor.h>
#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/io/zero_copy_stream_impl_lite.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

namespace hexapod {
namespace {

namespace pb = google::protobuf;

std::string formatError(const std::string& file, int line, int column, const std::string& field,
                        const std::string& reason) {
  std::ostringstream os;
  os << file;
  if (line > 0) os << ':' << line << ':' << column;
  os << ": ";
  if (!field.empty()) os << field << ": ";
  os << reason;
  return os.str();
}

// Keeps the first error the parser reports (later ones are usually consequences of it).
class FirstErrorCollector : public pb::io::ErrorCollector {
 public:
  void AddError(int line, pb::io::ColumnNumber column, const std::string& message) override {
    if (!has_error) {
      has_error = true;
      this->line = line;
      this->column = column;
      this->message = message;
    }
  }
  bool has_error = false;
  int line = 0;
  int column = 0;
  std::string message;
};

class SilentCollector : public pb::io::ErrorCollector {
 public:
  void AddError(int, pb::io::ColumnNumber, const std::string&) override {}
};

struct Token {
  pb::io::Tokenizer::TokenType type;
  std::string text;
  int line;
  int column;
};

std::vector<Token> tokenize(const std::string& text) {
  pb::io::ArrayInputStream input(text.data(), static_cast<int>(text.size()));
  SilentCollector silent;
  pb::io::Tokenizer tokenizer(&input, &silent);
  tokenizer.set_comment_style(pb::io::Tokenizer::SH_COMMENT_STYLE);
  std::vector<Token> tokens;
  while (tokenizer.Next()) {
    const auto& t = tokenizer.current();
    tokens.push_back({t.type, t.text, t.line, t.column});
  }
  return tokens;
}

std::string join(const std::string& parent, const std::string& child) {
  return parent.empty() ? child : parent + "." + child;
}

// The dotted field path the text at (line, column) (0-based) belongs to, reconstructed by
// following field names and braces up to that point. Used for syntax errors, where the
// parser reports a position but not the field.
std::string fieldPathAt(const std::string& text, const pb::Descriptor* root, int line, int column) {
  struct Frame {
    const pb::Descriptor* type = nullptr;
    std::string path;
    std::map<std::string, int> counts;
    bool list = false;      // inside "name: [ ... ]"
    std::string list_name;  // the repeated field's name (list frames)
    const pb::Descriptor* list_type = nullptr;
  };
  const std::vector<Token> tokens = tokenize(text);
  std::vector<Frame> stack(1);
  stack[0].type = root;
  std::string pending;  // field whose value has not been consumed yet
  std::string pending_name;
  const pb::Descriptor* pending_type = nullptr;

  // An identifier is a field name unless it is a value (enum, nan, inf, true...): values
  // follow ':' or '-', or sit in a list "[a, b]".
  auto isFieldName = [&](std::size_t i) {
    if (tokens[i].type != pb::io::Tokenizer::TYPE_IDENTIFIER) return false;
    if (i == 0) return true;
    const std::string& prev = tokens[i - 1].text;
    if (prev == ":" || prev == "-") return false;
    if (stack.back().list && (prev == "," || prev == "[")) return false;
    return true;
  };
  auto componentFor = [&](const std::string& name, bool count) {
    Frame& top = stack.back();
    const pb::FieldDescriptor* f = top.type ? top.type->FindFieldByName(name) : nullptr;
    std::string component = name;
    if (f && f->is_repeated()) {
      const int idx = count ? top.counts[name]++ : top.counts[name];
      component += "[" + std::to_string(idx) + "]";
    }
    pending_type = f ? f->message_type() : nullptr;
    return component;
  };

  std::size_t i = 0;
  for (; i < tokens.size(); ++i) {
    const Token& t = tokens[i];
    if (t.line > line || (t.line == line && t.column >= column)) break;
    if (isFieldName(i)) {
      pending_name = t.text;
      pending = join(stack.back().path, componentFor(t.text, true));
    } else if (t.text == "[" && i > 0 && tokens[i - 1].text == ":" && !pending.empty()) {
      Frame list;
      list.list = true;
      list.list_name = pending_name;
      list.list_type = pending_type;
      list.path = stack.back().path;
      stack.back().counts[pending_name]--;  // elements are counted one by one below
      stack.push_back(list);
      pending = join(list.path, pending_name);
    } else if (t.text == "{" || t.text == "<") {
      Frame f;
      if (stack.back().list) {
        Frame& parent = stack[stack.size() - 2];
        const int idx = parent.counts[stack.back().list_name]++;
        f.path = join(stack.back().path, stack.back().list_name + "[" + std::to_string(idx) + "]");
        f.type = stack.back().list_type;
      } else {
        f.path = pending;
        f.type = pending_type;
      }
      stack.push_back(f);
      pending.clear();
    } else if (t.text == "}" || t.text == ">" || t.text == "]") {
      if (stack.size() > 1) stack.pop_back();
      pending.clear();
    } else if (t.text != ":" && t.text != "," && t.text != ";" && t.text != "-") {
      if (!stack.back().list) pending.clear();  // a value: the field is complete
    }
  }
  if (i < tokens.size() && isFieldName(i)) {
    // The error is at a field name (e.g. an unknown field): name it.
    std::string component = tokens[i].text;
    const Frame& top = stack.back();
    const pb::FieldDescriptor* f = top.type ? top.type->FindFieldByName(component) : nullptr;
    if (f && f->is_repeated()) {
      auto it = top.counts.find(component);
      component += "[" + std::to_string(it == top.counts.end() ? 0 : it->second) + "]";
    }
    return join(top.path, component);
  }
  if (!pending.empty()) return pending;
  if (!stack.back().path.empty()) return stack.back().path;
  return "(top level)";
}

struct PathComponent {
  std::string name;
  int index = -1;  // -1: none given
};

std::vector<PathComponent> splitPath(const std::string& path) {
  std::vector<PathComponent> out;
  std::stringstream ss(path);
  std::string part;
  while (std::getline(ss, part, '.')) {
    PathComponent c;
    const auto open = part.find('[');
    if (open != std::string::npos) {
      const auto close = part.find(']', open);
      if (close == std::string::npos || close != part.size() - 1) {
        throw std::invalid_argument("bad field path '" + path + "'");
      }
      c.index = std::stoi(part.substr(open + 1, close - open - 1));
      part = part.substr(0, open);
    }
    if (part.empty()) throw std::invalid_argument("bad field path '" + path + "'");
    c.name = part;
    out.push_back(c);
  }
  return out;
}

}  // namespace

ConfigError::ConfigError(std::string file, int line, int column, std::string field,
                         std::string reason)
    : std::runtime_error(formatError(file, line, column, field, reason)),
      file_(std::move(file)),
      line_(line),
      column_(column),
      field_(std::move(field)),
      reason_(std::move(reason)) {}

ConfigError::ConfigError(std::string file, std::string reason)
    : ConfigError(std::move(file), 0, 0, "", std::move(reason)) {}

TextProtoLocations::TextProtoLocations(std::string path, const pb::Descriptor* root)
    : path_(std::move(path)),
      root_(root),
      tree_(std::make_unique<pb::TextFormat::ParseInfoTree>()) {}
TextProtoLocations::TextProtoLocations(TextProtoLocations&&) noexcept = default;
TextProtoLocations& TextProtoLocations::operator=(TextProtoLocations&&) noexcept = default;
TextProtoLocations::~TextProtoLocations() = default;

TextProtoLocations::Position TextProtoLocations::locate(const std::string& field_path) const {
  Position best;
  const pb::TextFormat::ParseInfoTree* tree = tree_.get();
  const pb::Descriptor* type = root_;
  for (const PathComponent& c : splitPath(field_path)) {
    if (type == nullptr)
      throw std::invalid_argument("field path '" + field_path + "' goes through a scalar");
    const pb::FieldDescriptor* f = type->FindFieldByName(c.name);
    if (f == nullptr) {
      throw std::invalid_argument("field path '" + field_path + "': " + type->full_name() +
                                  " has no field '" + c.name + "'");
    }
    if (c.index >= 0 && !f->is_repeated()) {
      throw std::invalid_argument("field path '" + field_path + "': '" + c.name +
                                  "' is not repeated");
    }
    const int idx = f->is_repeated() ? std::max(c.index, 0) : -1;
    if (tree != nullptr) {
      const auto loc = tree->GetLocation(f, idx);
      if (loc.line >= 0) {
        best = {loc.line + 1, loc.column + 1};
        tree = f->message_type() ? tree->GetTreeForNested(f, idx) : nullptr;
      } else {
        tree = nullptr;
      }
    }
    type = f->message_type();
  }
  return best;
}

void TextProtoLocations::fail(const std::string& field_path, const std::string& what) const {
  const Position p = locate(field_path);
  throw ConfigError(path_, p.line, p.column, field_path, what);
}

namespace {
// `allow_unknown`: skip fields the schema does not know (the collector keeps the parser's
// warning for each from stderr).
TextProtoLocations parse(const std::string& text, const std::string& name, pb::Message& msg,
                         bool allow_unknown) {
  msg.Clear();
  TextProtoLocations where(name, msg.GetDescriptor());
  FirstErrorCollector errors;
  pb::TextFormat::Parser parser;
  parser.RecordErrorsTo(&errors);
  parser.WriteLocationsTo(where.tree());
  parser.AllowUnknownField(allow_unknown);
  if (!parser.ParseFromString(text, &msg)) {
    if (!errors.has_error) throw ConfigError(name, "cannot be parsed as " + msg.GetTypeName());
    const std::string field = fieldPathAt(text, msg.GetDescriptor(), errors.line, errors.column);
    std::string what = errors.message;
    if (what.size() >= 5 && what.compare(what.size() - 5, 5, "got: ") == 0) what += "end of file";
    throw ConfigError(name, errors.line + 1, errors.column + 1, field, what);
  }
  return where;
}

std::string readConfigFile(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw ConfigError(path, "is a directory, not a configuration file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw ConfigError(path, std::string("cannot open configuration file: ") + std::strerror(errno));
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw ConfigError(path, "read error");
  return text.str();
}
}  // namespace

TextProtoLocations parseTextProto(const std::string& text, const std::string& name,
                                  pb::Message& msg) {
  return parse(text, name, msg, false);
}

TextProtoLocations loadTextProto(const std::string& path, pb::Message& msg) {
  return parseTextProto(readConfigFile(path), path, msg);
}

void loadTextProtoPart(const std::string& path, pb::Message& msg) {
  parse(readConfigFile(path), path, msg, true);
}

}  // namespace hexapod
