// Man page and bash completion from an App's own definitions, so neither can drift from the
// command line they describe.
#include "hexapod/cli/app.hpp"

#include <sstream>

namespace hexapod::cli {

namespace {

// roff-safe text: backslashes and hyphens escaped, a leading '.' or '\'' neutralised per line.
std::string roff(const std::string& text) {
  std::string out;
  bool line_start = true;
  for (char c : text) {
    if (line_start && (c == '.' || c == '\'')) out += "\\&";
    line_start = c == '\n';
    if (c == '\\')
      out += "\\e";
    else if (c == '-')
      out += "\\-";
    else
      out += c;
  }
  return out;
}

std::vector<const CLI::App*> allSubcommands(const CLI::App& app) {
  return app.get_subcommands([](const CLI::App*) { return true; });
}

bool shown(const CLI::Option* o) { return !o->get_group().empty(); }

void manOptions(std::ostringstream& m, const CLI::App& app) {
  for (const CLI::Option* o : app.get_options()) {
    if (!shown(o)) continue;
    m << ".TP\n.B " << roff(o->get_name(true, true));
    const std::string type = o->get_type_name();
    if (o->get_type_size() != 0 && !type.empty()) m << " \\fI" << roff(type) << "\\fR";
    m << "\n" << roff(o->get_description());
    if (!o->get_default_str().empty()) m << " (default: " << roff(o->get_default_str()) << ")";
    if (o->get_required()) m << " (required)";
    m << "\n";
  }
}

void manCommands(std::ostringstream& m, const CLI::App& app, const std::string& prefix) {
  for (const CLI::App* sub : allSubcommands(app)) {
    const std::string path = prefix + " " + sub->get_name();
    m << ".SS \"" << roff(path) << "\"\n" << roff(sub->get_description()) << "\n";
    manOptions(m, *sub);
    manCommands(m, *sub, path);
  }
}

std::string functionName(const std::string& name) {
  std::string f = "_";
  for (char c : name) f += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  return f;
}

std::string optionWords(const CLI::App& app) {
  std::string w;
  for (const CLI::Option* o : app.get_options()) {
    if (!shown(o)) continue;
    for (const auto& n : o->get_lnames()) w += " --" + n;
    for (const auto& n : o->get_snames()) w += " -" + n;
  }
  for (const CLI::App* sub : allSubcommands(app)) w += " " + sub->get_name();
  return w.empty() ? w : w.substr(1);
}

// Options whose value is a path: their completion is the file system.
void pathOptions(const CLI::App& app, std::vector<std::string>& out) {
  for (const CLI::Option* o : app.get_options()) {
    const std::string t = o->get_type_name();
    if (t.find("FILE") == std::string::npos && t.find("DIR") == std::string::npos &&
        t.find("PATH") == std::string::npos)
      continue;
    for (const auto& n : o->get_lnames()) out.push_back("--" + n);
    for (const auto& n : o->get_snames()) out.push_back("-" + n);
  }
  for (const CLI::App* sub : allSubcommands(app)) pathOptions(*sub, out);
}

bool pathPositional(const CLI::App& app) {
  for (const CLI::Option* o : app.get_options()) {
    const std::string t = o->get_type_name();
    if (o->get_positional() && !o->nonpositional() &&
        (t.find("FILE") != std::string::npos || t.find("DIR") != std::string::npos ||
         t.find("PATH") != std::string::npos))
      return true;
  }
  return false;
}

void completionCases(std::ostringstream& b, const CLI::App& app, const std::string& key) {
  b << "    \"" << key << "\") words=\"" << optionWords(app) << "\"";
  if (pathPositional(app)) b << "; files=1";  // a FILE positional: complete paths too
  b << " ;;\n";
  for (const CLI::App* sub : allSubcommands(app))
    completionCases(b, *sub, key.empty() ? sub->get_name() : key + " " + sub->get_name());
}

void commandNames(const CLI::App& app, std::vector<std::string>& out) {
  for (const CLI::App* sub : allSubcommands(app)) {
    out.push_back(sub->get_name());
    commandNames(*sub, out);
  }
}

}  // namespace

std::string manPage(const CLI::App& app) {
  std::ostringstream m;
  const std::string& name = app.get_name();
  std::string upper = name;
  for (char& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  const std::string desc = app.get_description();
  m << ".TH \"" << roff(upper) << "\" \"1\" \"\" \"hexapod " << version()
    << "\" \"Hexapod control system\"\n";
  m << ".SH NAME\n" << roff(name) << " \\- " << roff(desc.substr(0, desc.find('\n'))) << "\n";
  m << ".SH SYNOPSIS\n.B " << roff(name) << "\n[\\fIOPTIONS\\fR]";
  if (!allSubcommands(app).empty()) m << " \\fICOMMAND\\fR [\\fICOMMAND OPTIONS\\fR]";
  m << "\n.SH DESCRIPTION\n" << roff(desc) << "\n";
  m << ".SH OPTIONS\n";
  manOptions(m, app);
  if (!allSubcommands(app).empty()) {
    m << ".SH COMMANDS\n";
    manCommands(m, app, name);
  }
  const std::string footer = app.get_footer();
  if (!footer.empty()) m << ".SH NOTES\n.nf\n" << roff(footer) << "\n.fi\n";
  m << ".SH EXIT STATUS\n0 on success; 2 when the command line is wrong (the message names the "
       "option and what it accepts)"
    << (footer.empty() ? "." : "; the other codes are under NOTES.") << "\n";
  return m.str();
}

std::string bashCompletion(const CLI::App& app) {
  const std::string& name = app.get_name();
  const std::string fn = functionName(name);
  std::vector<std::string> paths, commands;
  pathOptions(app, paths);
  commandNames(app, commands);
  std::ostringstream b;
  b << "# bash completion for " << name << " (generated by " << name
    << " --generate-bash-completion)\n";
  b << fn << "() {\n";
  b << "  local cur=\"${COMP_WORDS[COMP_CWORD]}\" prev=\"\" key=\"\" w words i files=0\n";
  b << "  [ \"$COMP_CWORD\" -gt 0 ] && prev=\"${COMP_WORDS[COMP_CWORD-1]}\"\n";
  if (!paths.empty()) {
    b << "  case \"$prev\" in\n    ";
    for (std::size_t i = 0; i < paths.size(); ++i) b << (i ? "|" : "") << paths[i];
    b << ") COMPREPLY=($(compgen -f -- \"$cur\")); return ;;\n  esac\n";
  }
  // The command path typed so far ("", "loads", ...): words that name a (sub)command.
  b << "  for ((i = 1; i < COMP_CWORD; i++)); do\n";
  b << "    w=\"${COMP_WORDS[i]}\"\n";
  b << "    case \"$w\" in\n";
  if (!commands.empty()) {
    b << "      ";
    for (std::size_t i = 0; i < commands.size(); ++i) b << (i ? "|" : "") << commands[i];
    b << ") key=\"${key:+$key }$w\" ;;\n";
  }
  b << "      *) ;;\n    esac\n  done\n";
  b << "  case \"$key\" in\n";
  completionCases(b, app, "");
  b << "    *) words=\"\" ;;\n  esac\n";
  b << "  COMPREPLY=($(compgen -W \"$words\" -- \"$cur\"))\n";
  b << "  if [ \"$files\" = 1 ] && [ \"${cur#-}\" = \"$cur\" ]; then\n";
  b << "    COMPREPLY+=($(compgen -f -- \"$cur\"))\n  fi\n}\n";
  b << "complete -F " << fn << " " << name << "\n";
  return b.str();
}

}  // namespace hexapod::cli
