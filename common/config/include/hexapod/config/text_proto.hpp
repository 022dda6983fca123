#pragma once
// Generic loader for human-written configuration files in protobuf TEXT format (comments
// start with '#'). Every error names the file, the line and column, and the field:
//   <file>:<line>:<col>: <field path>: <what>
// for syntax errors, unknown fields, and the semantic checks a caller makes afterwards with
// TextProtoLocations::check()/fail(). See common/config/README.md.
#include <google/protobuf/message.h>
#include <google/protobuf/text_format.h>

#include <memory>
#include <stdexcept>
#include <string>

namespace hexapod {

/// A configuration file that cannot be used. what() is the full message
/// "<file>:<line>:<col>: <field>: <reason>" (line/col 1-based; "<file>: <reason>" when
/// there is no position, e.g. the file cannot be read).
class ConfigError : public std::runtime_error {
 public:
  ConfigError(std::string file, int line, int column, std::string field, std::string reason);
  /// No position (e.g. missing file).
  ConfigError(std::string file, std::string reason);

  const std::string& file() const { return file_; }
  int line() const { return line_; }                   ///< 1-based; 0 when unknown
  int column() const { return column_; }               ///< 1-based; 0 when unknown
  const std::string& field() const { return field_; }  ///< dotted path, e.g. "payload.mass_kg"
  const std::string& reason() const { return reason_; }

 private:
  std::string file_;
  int line_ = 0;
  int column_ = 0;
  std::string field_;
  std::string reason_;
};

/// Where each field of a parsed text-format file was written. Field paths are dotted, with
/// indices for repeated fields: "payload.mass_kg", "actuators.base_joints[2].x".
class TextProtoLocations {
 public:
  struct Position {
    int line = 0;    ///< 1-based; 0: nothing on the path was written
    int column = 0;  ///< 1-based
  };

  TextProtoLocations(std::string path, const google::protobuf::Descriptor* root);
  TextProtoLocations(TextProtoLocations&&) noexcept;
  TextProtoLocations& operator=(TextProtoLocations&&) noexcept;
  ~TextProtoLocations();

  const std::string& path() const { return path_; }
  /// The tree the parser fills (used by the loader).
  google::protobuf::TextFormat::ParseInfoTree* tree() { return tree_.get(); }

  /// Position of `field_path`. When that field was not written (a missing field), the
  /// position of the nearest enclosing message that was; {0, 0} when none was.
  /// Throws std::invalid_argument for a path that does not name a field of the schema.
  Position locate(const std::string& field_path) const;

  /// Throws ConfigError "<file>:<line>:<col>: <field_path>: <what>" (position from locate()).
  [[noreturn]] void fail(const std::string& field_path, const std::string& what) const;
  /// fail(field_path, what) unless ok.
  void check(bool ok, const std::string& field_path, const std::string& what) const {
    if (!ok) fail(field_path, what);
  }

 private:
  std::string path_;
  const google::protobuf::Descriptor* root_;
  std::unique_ptr<google::protobuf::TextFormat::ParseInfoTree> tree_;
};

/// Reads `path` and parses it as text format into `msg` (cleared first). Unknown fields,
/// syntax errors and a missing/unreadable file throw ConfigError. Returns the field
/// locations for the caller's semantic checks.
TextProtoLocations loadTextProto(const std::string& path, google::protobuf::Message& msg);

/// Same, parsing from a string; `name` is used as the file name in messages.
TextProtoLocations parseTextProto(const std::string& text, const std::string& name,
                                  google::protobuf::Message& msg);

/// Reads the part of `path` that `msg`'s schema knows (e.g. the `common` block of any service's
/// config): fields it does not know are skipped without a word; syntax errors and an
/// unreadable file throw ConfigError as loadTextProto does.
void loadTextProtoPart(const std::string& path, google::protobuf::Message& msg);

/// A parsed file: the message and where its fields were written.
template <class Msg>
struct TextProtoFile {
  Msg message;
  TextProtoLocations where;
};

/// Typed convenience: `auto f = loadTextProtoFile<hexapod::config::HexapodGeometry>(path);`
/// then `f.where.check(f.message.payload().mass_kg() > 0, "payload.mass_kg", "must be > 0")`.
template <class Msg>
TextProtoFile<Msg> loadTextProtoFile(const std::string& path) {
  Msg msg;
  TextProtoLocations where = loadTextProto(path, msg);
  return TextProtoFile<Msg>{std::move(msg), std::move(where)};
}

/// Typed convenience when no semantic checks are needed.
template <class Msg>
Msg loadTextProto(const std::string& path) {
  Msg msg;
  loadTextProto(path, msg);
  return msg;
}

}  // namespace hexapod
