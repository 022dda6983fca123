#include "hexapod/cli/app.hpp"

#include "hexapod/cli/version.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>

namespace hexapod::cli {

namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

}  // namespace

std::size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0U : 1U)});
      diag = up;
    }
  }
  return row[b.size()];
}

namespace {

struct NamedOption {
  std::string name;       ///< "--domain", "-h"
  bool takes_value;       ///< the next word is its value
  const CLI::App* owner;  ///< the (sub)command it belongs to
};

// Every option of `app` and its subcommands, and every subcommand name.
void collectNames(const CLI::App& app, std::vector<NamedOption>& options,
                  std::vector<std::string>& commands) {
  for (const CLI::Option* o : app.get_options()) {
    const bool value = o->get_type_size() != 0;
    for (const auto& n : o->get_lnames()) options.push_back({"--" + n, value, &app});
    for (const auto& n : o->get_snames()) options.push_back({"-" + n, value, &app});
  }
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) {
    commands.push_back(sub->get_name());
    collectNames(*sub, options, commands);
  }
}

std::string commandPath(const CLI::App& app);

bool looksLikeOption(const std::string& tok) {
  if (tok.size() < 2 || tok[0] != '-') return false;
  double v = 0;
  return !parseNumber(tok, v);  // "-5" is a value, not an option
}

// The hints printed after a usage error: each unknown option or command with its closest names.
std::vector<std::string> hints(const CLI::App& app, const std::vector<std::string>& args) {
  std::vector<NamedOption> options;
  std::vector<std::string> commands, names, out;
  collectNames(app, options, commands);
  for (const auto& o : options) names.push_back(o.name);
  // The command chain the user selected: an option of another command is misplaced, not unknown.
  std::vector<const CLI::App*> chain = {&app};
  for (auto subs = app.get_subcommands(); !subs.empty(); subs = subs.front()->get_subcommands())
    chain.push_back(subs.front());
  const auto isCommand = [&](const std::string& a) {
    return std::find(commands.begin(), commands.end(), a) != commands.end();
  };
  bool command_given = std::any_of(args.begin(), args.end(), isCommand);
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--") break;
    if (looksLikeOption(a)) {
      const std::size_t eq = a.find('=');
      const std::string name = a.substr(0, eq);
      std::vector<const NamedOption*> known;
      for (const auto& o : options)
        if (o.name == name) known.push_back(&o);
      // The next word is this option's value: for a known option that takes one, and for an
      // unknown option when the word is no command (a guess, but "--domian 5" is the usual case).
      const bool takes_next =
          eq == std::string::npos && i + 1 < args.size() && !looksLikeOption(args[i + 1]) &&
          (!known.empty() ? known.front()->takes_value : !isCommand(args[i + 1]));
      if (takes_next) ++i;
      const bool here = std::any_of(known.begin(), known.end(), [&](const NamedOption* o) {
        return std::find(chain.begin(), chain.end(), o->owner) != chain.end();
      });
      if (here) continue;
      if (!known.empty()) {
        std::string owners;
        for (const NamedOption* o : known)
          owners.append(owners.empty() ? "'" : ", '").append(commandPath(*o->owner)).append("'");
        std::string hint = "'" + name + "' is not an option of '";
        hint.append(commandPath(*chain.back())).append("'; it belongs to ").append(owners);
        out.push_back(std::move(hint));
        continue;
      }
      const auto near = closest(name, names);
      out.push_back("unknown option '" + name + "'" +
                    (near.empty() ? std::string() : "; did you mean '" + near.front() + "'?"));
    } else if (!commands.empty() && !command_given) {
      // The first word that is no command is the misspelt one; the rest are its arguments.
      const auto near = closest(a, commands);
      std::string all;
      for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; }))
        all += (all.empty() ? "" : ", ") + sub->get_name();
      out.push_back(
          "unknown command '" + a + "'" +
          (near.empty() ? " (commands: " + all + ")" : "; did you mean '" + near.front() + "'?"));
      command_given = true;
    }
  }
  return out;
}

std::string commandPath(const CLI::App& app) {
  std::string path = app.get_name();
  for (const CLI::App* p = app.get_parent(); p != nullptr; p = p->get_parent())
    path.insert(0, p->get_name() + " ");
  return path;
}

// The deepest subcommand the user selected (its --help is the one to point at).
const CLI::App* selected(const CLI::App& app) {
  const CLI::App* cur = &app;
  for (;;) {
    const auto subs = cur->get_subcommands();
    if (subs.empty()) return cur;
    cur = subs.front();
  }
}

const char* typeName(Dimension dim) {
  switch (dim) {
    case Dimension::Length:
      return "LENGTH";
    case Dimension::Angle:
      return "ANGLE";
    case Dimension::Time:
      return "TIME";
    case Dimension::Frequency:
      return "FREQUENCY";
    case Dimension::Force:
      return "FORCE";
    case Dimension::Mass:
      return "MASS";
  }
  return "QUANTITY";
}

std::string siUnit(Dimension dim) {
  const std::string all = unitList(dim);
  return all.substr(0, all.find(','));
}

}  // namespace

const char* version() { return HEXAPOD_VERSION; }

void applyConventions(CLI::App& app) {
  app.set_help_flag("-h,--help", "Print this help and exit");
  app.set_version_flag("--version", app.get_name() + " " + version(), "Print the version and exit");
  app.get_formatter()->column_width(34);
}

std::optional<int> parse(CLI::App& app, int argc, const char* const* argv, Streams s) {
  std::vector<std::string> args;
  for (int i = 1; i < argc; ++i) args.emplace_back(argv[i]);
  return parse(app, std::move(args), s);
}

std::optional<int> parse(CLI::App& app, std::vector<std::string> args, Streams s) {
  // The generators are hidden: they exist for the build (man pages, completion), not people.
  if (args.size() == 1 && args[0] == "--generate-man") {
    s.out << manPage(app);
    return 0;
  }
  if (args.size() == 1 && args[0] == "--generate-bash-completion") {
    s.out << bashCompletion(app);
    return 0;
  }
  std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 takes them reversed
  try {
    app.parse(reversed);
  } catch (const CLI::Success& e) {
    return app.exit(e, s.out, s.err);  // --help, --version: stdout, exit 0
  } catch (const CLI::ParseError& e) {
    const CLI::App* where = selected(app);
    const auto found = hints(app, args);
    // CLI11 lists unexpected arguments in its own (reversed) order; the hints say it better.
    if (dynamic_cast<const CLI::ExtrasError*>(&e) != nullptr && !found.empty()) {
      for (const auto& h : found) s.err << app.get_name() << ": " << h << "\n";
    } else {
      s.err << app.get_name() << ": " << e.what() << "\n";
      for (const auto& h : found) s.err << "  " << h << "\n";
    }
    const auto subs = where->get_subcommands([](const CLI::App*) { return true; });
    if (where->get_subcommands().empty() && !subs.empty() &&
        std::string(e.what()).find("subcommand") != std::string::npos) {
      std::string names;
      for (const CLI::App* sub : subs) names += (names.empty() ? "" : ", ") + sub->get_name();
      s.err << "  commands: " << names << "\n";
    }
    s.err << "Run '" << commandPath(*where) << " --help' for the options.\n";
    return kExitUsage;
  }
  return std::nullopt;
}

CLI::Option* addQuantity(CLI::App& app, const std::string& name, double& si, Dimension dim,
                         const std::string& description, const QuantitySpec& spec) {
  static const char* const kRate[] = {"", "/s", "/s^2", "/s^3"};
  if (spec.per_s < 0 || spec.per_s > 3) throw std::logic_error("addQuantity: per_s 0..3");
  const std::string shown = spec.unit.empty() ? siUnit(dim) : spec.unit;
  const std::string rate = kRate[spec.per_s];
  const auto display = [&, shown, rate](double v) { return formatQuantity(v, dim, shown) + rate; };
  (void)formatQuantity(0, dim, shown);  // a display unit of the wrong dimension is our bug
  std::string range;
  if (std::isfinite(spec.min) && std::isfinite(spec.max))
    range = display(spec.min) + " to " + display(spec.max);
  else if (std::isfinite(spec.min))
    range = "at least " + display(spec.min);
  else if (std::isfinite(spec.max))
    range = "at most " + display(spec.max);

  CLI::Validator check(
      [dim, spec, range](std::string& text) -> std::string {
        double v = 0;
        try {
          v = parseQuantity(text, dim, spec.per_s);
        } catch (const QuantityError& e) {
          return e.what();
        }
        if (v < spec.min || v > spec.max) return "'" + text + "' is out of range: " + range;
        char buf[40];
        std::snprintf(buf, sizeof buf, "%.17g", v);
        text = buf;  // what CLI11 converts into `si`
        return {};
      },
      "", "quantity");
  std::string desc = description + " [" + unitList(dim) + "]" + (spec.per_s ? rate : "");
  if (!range.empty()) desc += " (" + range + ")";
  CLI::Option* opt = app.add_option(name, si, desc)->transform(check);
  opt->type_name(std::string(typeName(dim)) + rate);
  if (std::isfinite(si)) opt->default_str(display(si));
  return opt;
}

CLI::Option* addDomain(CLI::App& app, int& domain, const std::string& description) {
  CLI::Validator check(
      [](std::string& text) -> std::string {
        double v = 0;
        if (!parseNumber(text, v) || v != std::floor(v) || v < 0 || v > 232)
          return "'" + text + "' is not a DDS domain id (an integer 0 to 232)";
        return {};
      },
      "", "domain");
  return app.add_option("--domain", domain, description)->check(check)->type_name("N");
}

std::vector<std::string> closest(const std::string& word,
                                 const std::vector<std::string>& candidates) {
  const std::string w = lower(word);
  std::vector<std::pair<std::size_t, std::string>> scored;
  for (const auto& c : candidates) {
    const std::string lc = lower(c);
    std::size_t d = editDistance(w, lc);
    const std::size_t bare = w.find_first_not_of('-');
    if (bare != std::string::npos && w.size() - bare >= 2 && lc.rfind(w, 0) == 0) d = 1;
    const std::size_t allowed = std::max<std::size_t>(2, lc.size() / 3);
    if (d <= allowed) scored.emplace_back(d, c);
  }
  std::stable_sort(scored.begin(), scored.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<std::string> out;
  for (const auto& [d, c] : scored) {
    if (std::find(out.begin(), out.end(), c) == out.end()) out.push_back(c);
    if (out.size() == 3) break;
  }
  return out;
}

}  // namespace hexapod::cli
