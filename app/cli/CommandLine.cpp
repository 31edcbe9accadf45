#include "app/cli/CommandLine.h"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <map>
#include <memory>

#include "app/cli/Commands.h"
#include "app/cli/Version.h"
#include "geo/Error.h"

namespace tc::cli {

namespace {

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
        ->expected(0, 1 << 20)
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
    const std::string name = std::string("--") + s.name;
    std::string group = s.group;
    group[0] = char(std::toupper(static_cast<unsigned char>(group[0])));
    if (s.type == render::OptionType::Flag) {
      sub.add_flag(name, p.flags[name], s.help)->group(group + " options");
    } else {
      const std::string def = s.get(defaults);
      sub.add_option(name, p.values[name], describe(s.help, s.unit, def.empty() ? "\"\"" : def))
          ->type_name(typeName(s))
          ->multi_option_policy(CLI::MultiOptionPolicy::TakeLast)
          ->group(group + " options");
    }
  }
}

/// The unknown option among CLI11's leftovers, with the nearest known name.
std::string unknownOption(const CLI::App& sub, const std::vector<std::string>& extras) {
  std::vector<std::string> names;
  for (const CLI::Option* o : sub.get_options()) {
    for (const std::string& l : o->get_lnames()) names.push_back("--" + l);
    for (const std::string& s : o->get_snames()) names.push_back("-" + s);
  }
  for (const std::string& e : extras) {
    if (e.size() < 2 || e[0] != '-') continue;
    const std::string key = e.substr(0, e.find('='));
    const std::string near = render::nearestName(key, names);
    return "unknown option " + key + (near.empty() ? "" : "; did you mean " + near + "?") + " (see " + sub.get_name() +
           " --help)";
  }
  return "unexpected argument '" + extras.front() + "' (see " + sub.get_name() + " --help)";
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
  CLI::App app(
      "terracast: GPU ray casting of digital surface models of any size over tile clipmaps "
      "(Feldmann & Hinrichs 2012)",
      "terracast");
  app.footer("Run 'terracast COMMAND --help' for a command's options.");
  bool showVersion = false;
  app.add_flag("--version", showVersion, "print the version and exit");
  app.allow_extras();
  const std::vector<CommandDecl>& cmds = commands();
  std::vector<Parsed> parsed(cmds.size());
  std::vector<CLI::App*> subs;
  for (size_t i = 0; i < cmds.size(); ++i) {
    CLI::App* sub = app.add_subcommand(cmds[i].name, cmds[i].summary);
    sub->allow_extras();
    if (*cmds[i].footer) sub->footer(cmds[i].footer);
    declare(*sub, cmds[i], parsed[i]);
    subs.push_back(sub);
  }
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
    std::fprintf(stderr, "terracast: %s\n", e.what());
    return 1;
  }
  if (showVersion) {
    std::printf("terracast %s\n", version());
    return 0;
  }
  for (size_t i = 0; i < cmds.size(); ++i) {
    if (!subs[i]->parsed()) continue;
    const CommandDecl& c = cmds[i];
    try {
      if (!subs[i]->remaining().empty()) throw Error(unknownOption(*subs[i], subs[i]->remaining()));
      Args a;
      a.positional = parsed[i].positional;
      if (int(a.positional.size()) > c.maxPositionals)
        throw Error("unexpected argument '" + a.positional[size_t(c.maxPositionals)] + "' (see terracast " + c.name +
                    " --help)");
      if (int(a.positional.size()) < c.minPositionals)
        throw Error(std::string("needs ") + c.positionals + " (see terracast " + c.name + " --help)");
      for (const auto& [k, v] : parsed[i].values)
        if (subs[i]->count(k)) a.values[k] = v;
      for (const auto& [k, on] : parsed[i].flags)
        if (on) a.flags.insert(k);
      return c.run(a);
    } catch (const tc::Error& e) {
      std::fprintf(stderr, "terracast %s: %s\n", c.name, e.what());
      return 1;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "terracast %s: internal error: %s\n", c.name, e.what());
      return 3;
    }
  }
  if (!app.remaining().empty()) {
    const std::string first = app.remaining().front();
    std::vector<std::string> names;
    for (const CommandDecl& c : cmds) names.push_back(c.name);
    const std::string near = render::nearestName(first, names);
    std::fprintf(stderr, "terracast: unknown command '%s'%s (see terracast --help)\n", first.c_str(),
                 near.empty() ? "" : ("; did you mean " + near + "?").c_str());
    return 1;
  }
  std::fputs(app.help().c_str(), stderr);
  std::fputs("terracast: a command is required\n", stderr);
  return 1;
}

}  // namespace tc::cli
