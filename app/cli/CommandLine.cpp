#include "app/cli/CommandLine.h"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <string_view>

#include "app/cli/Commands.h"
#include "app/cli/Version.h"
#include "geo/Error.h"

namespace tc::cli {

namespace {

/// CLI11's usage line shows a positional declared to take up to 2^20 values (so that extras reach
/// checkPositionals, which names them) as "STORE(0x)": it is one.
class UsageFormatter : public CLI::Formatter {
 public:
  std::string make_option_usage(const CLI::Option* opt) const override {
    if (opt->get_expected_max() == 1 << 20) return "[" + make_option_name(opt, true) + "]";
    return CLI::Formatter::make_option_usage(opt);
  }
};

/// "help (unit; default: X)" — CLI11's formatter shows the description as given.
std::string describe(const std::string& help, const std::string& unit, const std::string& def) {
  std::string d = help;
  std::string extra = unit;
  if (!def.empty()) extra += (extra.empty() ? "" : "; ") + std::string("default: ") + def;
  if (!extra.empty()) d += " (" + extra + ")";
  return d;
}

std::string typeName(const render::OptionSpec& s) {
  using T = render::OptionType;
  switch (s.type) {
    case T::Real:
      return "X";
    case T::Int:
      return "N";
    case T::Choice: {
      std::string c;
      for (size_t i = 0; i < s.choices.size(); ++i) c += (i ? "|" : "") + std::string(s.choices[i]);
      return c;
    }
    case T::OnOff:
      return "on|off";
    case T::Flag:
      return "";
    case T::Text:
      return "NAME";
    case T::Size:
      return "WxH";
    case T::Sun:
      return "AZ,EL";
    case T::Range:
      return "LO/HI|auto";
  }
  return "VALUE";
}

/// What one subcommand parsed into (CLI11 writes the strings; flags are counted).
struct Parsed {
  std::vector<std::string> positional;
  std::map<std::string, std::string> values;
  std::map<std::string, bool> flags;
};

void declare(CLI::App& sub, const CommandDecl& c, Parsed& p) {
  if (c.maxPositionals > 0)
    sub.add_option(c.positionals, p.positional, c.positionalHelp)
        ->expected(0, c.maxPositionals > 1 ? CLI::detail::expected_max_vector_size : 1 << 20)
        ->type_name("");  // counted below
  for (const OptionDecl& o : c.options) {
    if (!o.value) {
      sub.add_flag(o.name, p.flags[o.name], o.help);
    } else {
      sub.add_option(o.name, p.values[o.name], describe(o.help, o.unit, o.def))
          ->type_name(o.value)
          ->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);  // a repeated option: the last wins
    }
  }
  if (!c.renderScope) return;
  const render::RenderOptions defaults;
  for (const render::OptionSpec& s : render::optionTable()) {
    if (!(s.scope & c.renderScope)) continue;
    if (c.skipGroup && std::string_view(s.group) == c.skipGroup) continue;
    const std::string name = std::string("--") + s.name;
    std::string group = s.group;
    group[0] = char(std::toupper(static_cast<unsigned char>(group[0])));
    if (s.type == render::OptionType::Flag) {
      sub.add_flag(name, p.flags[name], s.help)->group(group + " options");
    } else {
      const std::string def = s.get(defaults);
      CLI::Option* opt = sub.add_option(name, p.values[name], describe(s.help, s.unit, def.empty() ? "\"\"" : def))
                             ->type_name(typeName(s))
                             ->group(group + " options");
      // A repeated option: the last wins, but placemarks add up (the option's list, ';' between).
      if (std::string_view(s.name) == "placemark")
        opt->delimiter(';')->multi_option_policy(CLI::MultiOptionPolicy::Join);
      else
        opt->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
    }
  }
}

/// The unknown option among CLI11's leftovers, with the nearest known name.
std::string unknownOption(const CLI::App& sub, const std::string& path, const std::vector<std::string>& extras) {
  std::vector<std::string> names;
  for (const CLI::Option* o : sub.get_options()) {
    for (const std::string& l : o->get_lnames()) names.push_back("--" + l);
    for (const std::string& s : o->get_snames()) names.push_back("-" + s);
  }
  for (const std::string& e : extras) {
    if (e.size() < 2 || e[0] != '-') continue;
    const std::string key = e.substr(0, e.find('='));
    const std::string near = render::nearestName(key, names);
    return "unknown option " + key + (near.empty() ? "" : "; did you mean " + near + "?") + " (see " + path +
           " --help)";
  }
  return "unexpected argument '" + extras.front() + "' (see " + path + " --help)";
}

/// A declared command: its CLI11 subcommand, what it parsed into, and its own subcommands.
/// Held by pointer: CLI11 keeps references into `parsed`.
struct Node {
  const CommandDecl* decl = nullptr;
  const Node* parent = nullptr;  ///< null for a command of the program
  CLI::App* app = nullptr;
  std::string path;  ///< "terracast bench views", for messages
  Parsed parsed;
  std::vector<std::unique_ptr<Node>> children;
};

std::unique_ptr<Node> declareTree(CLI::App& parent, const CommandDecl& c, const std::string& parentPath,
                                  const Node* parentNode = nullptr) {
  auto n = std::make_unique<Node>();
  n->decl = &c;
  n->parent = parentNode;
  n->path = parentPath + " " + c.name;
  n->app = parent.add_subcommand(c.name, c.summary);
  n->app->allow_extras();
  if (*c.footer) n->app->footer(c.footer);
  declare(*n->app, c, n->parsed);
  for (const CommandDecl& s : c.subcommands) n->children.push_back(declareTree(*n->app, s, n->path, n.get()));
  return n;
}

/// The command the line named: the deepest parsed one below `n`.
const Node& deepestParsed(const Node& n) {
  for (const std::unique_ptr<Node>& k : n.children)
    if (k->app->parsed()) return deepestParsed(*k);
  return n;
}

/// Whether the line gave `n` anything of its own (options, positionals, leftovers).
bool gaveAnything(const Node& n) {
  for (const auto& kv : n.parsed.values)
    if (n.app->count(kv.first)) return true;
  for (const auto& kv : n.parsed.flags)
    if (kv.second) return true;
  return !n.parsed.positional.empty() || !n.app->remaining().empty();
}

/// The positionals' count, and a misspelt subcommand (`terracast bench wiews ...`, which would
/// read as a positional); throws tc::Error.
void checkPositionals(const Node& n, const std::vector<std::string>& positional) {
  const CommandDecl& c = *n.decl;
  if (!c.subcommands.empty() && !positional.empty()) {
    std::vector<std::string> names;
    for (const CommandDecl& s : c.subcommands) names.push_back(s.name);
    const std::string near = render::nearestName(positional[0], names);
    std::error_code ec;
    if (!near.empty() && !std::filesystem::exists(positional[0], ec))
      throw Error("unknown subcommand '" + positional[0] + "'; did you mean " + near + "? (see " + n.path + " --help)");
  }
  if (int(positional.size()) > c.maxPositionals)
    throw Error("unexpected argument '" + positional[size_t(c.maxPositionals)] + "' (see " + n.path + " --help)");
  if (int(positional.size()) < c.minPositionals)
    throw Error(std::string("needs ") + c.positionals + " (see " + n.path + " --help)");
}

/// Checks the positionals and leftovers, builds Args and runs the command; the exit status.
int runNode(const Node& n) {
  const CommandDecl& c = *n.decl;
  try {
    if (!n.app->remaining().empty()) throw Error(unknownOption(*n.app, n.path, n.app->remaining()));
    // `terracast bench --height-scale 3 views ...`: bench's options do not reach views.
    for (const Node* p = n.parent; p; p = p->parent)
      if (gaveAnything(*p))
        throw Error(std::string("options and arguments go after '") + c.name + "' (see " + n.path + " --help)");
    if (!c.run) throw Error("a subcommand is required (see " + n.path + " --help)");
    checkPositionals(n, n.parsed.positional);
    Args a;
    a.positional = n.parsed.positional;
    for (const auto& [k, v] : n.parsed.values)
      if (n.app->count(k)) a.values[k] = v;
    for (const auto& [k, on] : n.parsed.flags)
      if (on) a.flags.insert(k);
    return c.run(a);
  } catch (const tc::Error& e) {
    std::fprintf(stderr, "%s: %s\n", n.path.c_str(), e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: internal error: %s\n", n.path.c_str(), printable(e.what()).c_str());
    return 3;
  }
}

}  // namespace

const char* version() { return TC_VERSION; }

render::RenderOptions renderOptionsFrom(const Args& a) {
  render::RenderOptions ro;
  for (const render::OptionSpec& s : render::optionTable()) {
    const std::string name = std::string("--") + s.name;
    if (s.type == render::OptionType::Flag) {
      if (a.flags.count(name)) s.apply(ro, "on");
    } else if (auto v = a.get(name)) {
      s.apply(ro, *v);
    }
  }
  render::validate(ro);
  return ro;
}

int runCommandLine(int argc, char** argv) {
  const std::string prog = programName();
  CLI::App app(
      "terracast: GPU ray casting of digital surface models of any size over tile clipmaps "
      "(Feldmann & Hinrichs 2012)",
      prog);
  app.footer(programFooter());
  app.formatter(std::make_shared<UsageFormatter>());
  bool showVersion = false;
  app.add_flag("--version", showVersion, "print the version and exit");
  app.allow_extras();
  std::vector<std::unique_ptr<Node>> roots;
  for (const CommandDecl& c : commands()) roots.push_back(declareTree(app, c, prog));
  // "--name=" with nothing after '=' is an empty value (CLI11 would take the next argument).
  std::vector<std::string> args;
  for (int i = argc - 1; i >= 1; --i) {  // CLI11 wants them reversed
    const std::string s = argv[i];
    if (s.size() > 3 && s.rfind("--", 0) == 0 && s.back() == '=' && s.find('=') == s.size() - 1) {
      args.push_back("");
      args.push_back(s.substr(0, s.size() - 1));
    } else {
      args.push_back(s);
    }
  }
  try {
    app.parse(args);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);  // the help of the command given (CLI11 delegates), exit 0
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "%s: %s\n", prog.c_str(), printable(e.what()).c_str());
    return 1;
  }
  if (showVersion) {
    std::printf("terracast %s\n", version());
    return 0;
  }
  for (const std::unique_ptr<Node>& r : roots)
    if (r->app->parsed()) return runNode(deepestParsed(*r));
  if (!app.remaining().empty()) {
    const std::string first = app.remaining().front();
    std::vector<std::string> names;
    for (const CommandDecl& c : commands()) names.push_back(c.name);
    const std::string near = render::nearestName(first, names);
    std::fprintf(stderr, "%s: unknown command '%s'%s (see %s --help)\n", prog.c_str(), printable(first).c_str(),
                 near.empty() ? "" : ("; did you mean " + near + "?").c_str(), prog.c_str());
    return 1;
  }
  std::fputs(app.help().c_str(), stderr);
  std::fprintf(stderr, "%s: a command is required\n", prog.c_str());
  return 1;
}

}  // namespace tc::cli
