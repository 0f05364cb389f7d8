// ar3's option layer: commands declared as a table (names, value, help),
// parsed by CLI11 (libcli11-dev), values converted with messages that name
// the option. Generic: tools/ar3.cpp declares the commands and calls the
// library; this file knows no command. A Request_error is a usage error
// (exit status 2, with a hint to --help); any other exception exit status 1.
#ifndef AR3_TOOLS_COMMAND_LINE_H
#define AR3_TOOLS_COMMAND_LINE_H

#include <Anisotropic_remeshing_3/io/read_write.h>
#include <Anisotropic_remeshing_3/jobs/metric_source.h>
#include <Anisotropic_remeshing_3/text_format.h>

#include <CLI/CLI.hpp>

#include <charconv>
#include <cmath>
#include <functional>
#include <iostream>
#include <map>
#include <string>
#include <vector>

namespace ar3_cli {

using Anisotropic_remeshing_3::Request_error;

// ============================================================================
// Options: declared in a table (names, value, help), parsed by CLI11. The
// first spelling is an option's name. mmg3d's single-dash spellings (-in,
// -sol, -hgrad, ...) are taken as the option's long name. Values are converted
// here, so a bad one is named with the option ("option --hgrad: 'abc' is not
// a number"). A Request_error is a usage error: exit status 2.
// ============================================================================

enum class Arity { flag, value, optional_value };

struct Option {
  std::vector<std::string> names;
  Arity arity = Arity::flag;
  std::string metavar, help;
};
Option flag(std::vector<std::string> names, std::string help) {
  return {std::move(names), Arity::flag, "", std::move(help)};
}
Option value(std::vector<std::string> names, std::string metavar, std::string help) {
  return {std::move(names), Arity::value, std::move(metavar), std::move(help)};
}

struct Arguments;
struct Command {
  std::string name, brief, synopsis, summary;
  std::vector<std::string> positionals;  // metavars, all required but the last `optional_positionals`
  std::vector<Option> options;
  std::string epilog = {};
  std::function<int(const Arguments&)> run;
  std::size_t optional_positionals = 0;
};

struct Arguments {
  std::map<std::string, std::string> values;  // option name -> value ("" for flags)
  std::vector<std::string> positionals;
  bool has(const std::string& name) const { return values.count(name) != 0; }
  std::string get(const std::string& name, const std::string& fallback = "") const {
    auto it = values.find(name);
    return it == values.end() ? fallback : it->second;
  }
  double real(const std::string& name, double fallback) const {
    if (!has(name)) return fallback;
    const std::string& s = values.at(name);
    double x = 0.0;
    auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), x);
    if (ec != std::errc() || end != s.data() + s.size() || std::isnan(x))
      throw Request_error("option " + name + ": '" + s + "' is not a number");
    return x;
  }
  double finite(const std::string& name, double fallback) const {
    const double x = real(name, fallback);
    if (!std::isfinite(x)) throw Request_error("option " + name + ": '" + get(name) + "' is not a number");
    return x;
  }
  int integer(const std::string& name, int fallback, int minimum) const {
    if (!has(name)) return fallback;
    const std::string& s = values.at(name);
    int x = 0;
    auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), x);
    if (ec != std::errc() || end != s.data() + s.size())
      throw Request_error("option " + name + ": '" + s + "' is not an integer");
    if (x < minimum) throw Request_error("option " + name + ": must be >= " + std::to_string(minimum) + ", got " + s);
    return x;
  }
  std::string required(const std::string& name, const std::string& what) const {
    if (!has(name) || get(name).empty()) throw Request_error("missing " + what);
    return get(name);
  }
};

bool looks_like_mesh_or_solution(const std::string& s) {
  return Anisotropic_remeshing_3::io::is_mesh_output(s) ||
         Anisotropic_remeshing_3::text_format::lower_extension(s) == ".sol" ||
         Anisotropic_remeshing_3::text_format::lower_extension(s) == ".solb";
}

/// The spelling CLI11 knows an option by: its first "--long" or "-x" name, else "--" + the name.
std::string cli_name(const Option& o) {
  for (const std::string& n : o.names)
    if (n.rfind("--", 0) == 0 || n.size() == 2) return n;
  return "-" + o.names.front();
}

/// The hidden CLI11 flag that stands for an optional-value option given without its value.
std::string without_value(const Option& o) { return cli_name(o) + "-without-value"; }

Arguments parse(const Command& cmd, int argc, char** argv) {
  // Spellings CLI11 cannot declare (mmg3d's -hgrad ...) become the option's
  // CLI11 name; an optional value is only the next argument when it is
  // neither an option nor a mesh or solution file.
  std::vector<std::string> args;
  for (int i = 2; i < argc; ++i) {
    std::string s = argv[i];
    if (s == "--") {
      for (; i < argc; ++i) args.push_back(argv[i]);
      break;
    }
    const Option* found = nullptr;
    for (const Option& o : cmd.options)
      for (const std::string& n : o.names)
        if (n == s) found = &o;
    if (found && found->arity == Arity::optional_value) {
      const bool value_follows = i + 1 < argc && argv[i + 1][0] != '-' && !looks_like_mesh_or_solution(argv[i + 1]);
      s = value_follows ? cli_name(*found) + "=" + argv[++i] : without_value(*found);
    } else if (found) {
      s = cli_name(*found);
    }
    args.push_back(s);
  }
  CLI::App app(cmd.summary, "ar3 " + cmd.name);
  app.set_help_flag();  // --help is answered before parsing
  app.allow_extras();   // unknown options are reported below, by name
  std::map<std::string, std::string> stored;
  std::map<std::string, std::vector<CLI::Option*>> declared;
  for (const Option& o : cmd.options) {
    std::string names;
    for (const std::string& n : o.names)
      if (n.rfind("--", 0) == 0 || n.size() == 2) names += (names.empty() ? "" : ",") + n;
    if (names.empty()) names = cli_name(o);
    CLI::Option* opt = o.arity == Arity::flag
                           ? app.add_flag(names, o.help)
                           : app.add_option(names, stored[o.names.front()], o.help)->allow_extra_args(false);
    declared[o.names.front()].push_back(opt->multi_option_policy(CLI::MultiOptionPolicy::Throw));
    if (o.arity == Arity::optional_value) declared[o.names.front()].push_back(app.add_flag(without_value(o)));
  }
  Arguments a;
  app.add_option("arguments", a.positionals);
  std::vector<std::string> reversed(args.rbegin(), args.rend());
  try {
    app.parse(reversed);
  } catch (const CLI::ParseError& e) {
    const std::string what = e.what();
    const std::string option = what.substr(0, what.find(':'));
    if (what.find("At Most") != std::string::npos)
      throw Request_error("option " + option + " given twice (or under two spellings)");
    throw Request_error("option " + option + " needs a value");
  }
  for (const std::string& r : app.remaining())
    if (r != "--")
      throw Request_error((r[0] == '-' ? "unknown option '" : "unexpected argument '") + r.substr(0, r.find('=')) +
                          "'");
  for (const auto& [name, opts] : declared) {
    std::size_t count = 0;
    for (const CLI::Option* o : opts) count += o->count();
    if (count > 1) throw Request_error("option " + name + " given twice (or under two spellings)");
    if (count == 1) a.values[name] = opts[0]->count() && stored.count(name) ? stored[name] : "";
  }
  if (a.has("-in")) {  // mmg3d's -in IN fills the positional
    if (!a.positionals.empty())
      throw Request_error("the input is given twice (as -in and as " + a.positionals[0] + ")");
    a.positionals.insert(a.positionals.begin(), a.get("-in"));
  }
  if (a.positionals.size() < cmd.positionals.size() - cmd.optional_positionals)
    throw Request_error("missing " + cmd.positionals[a.positionals.size()]);
  if (a.positionals.size() > cmd.positionals.size())
    throw Request_error("unexpected argument '" + a.positionals[cmd.positionals.size()] + "'");
  return a;
}

std::string help_text(const Command& cmd) {
  std::string s = "usage: " + cmd.synopsis + "\n\n" + cmd.summary + "\n";
  if (!cmd.options.empty()) s += "\noptions:\n";
  for (const Option& o : cmd.options) {
    std::string names;
    for (const std::string& n : o.names) names += (names.empty() ? "" : ", ") + n;
    if (o.arity == Arity::value) names += " " + o.metavar;
    if (o.arity == Arity::optional_value) names += " [" + o.metavar + "]";
    s += "  " + names + (names.size() < 26 ? std::string(26 - names.size(), ' ') : "\n" + std::string(28, ' '));
    for (char c : o.help) s += c == '\n' ? "\n" + std::string(28, ' ') : std::string(1, c);
    s += "\n";
  }
  if (!cmd.epilog.empty()) s += "\n" + cmd.epilog + "\n";
  return s;
}

/// The program: `NAME --help`, `NAME COMMAND --help`, or the command run on its arguments.
inline int run_command_line(const std::string& program, const std::string& about, const std::vector<Command>& cmds,
                            int argc, char** argv) {
  std::string main_help = "usage: " + program + " COMMAND [ARGS] [OPTIONS]\n\n" + about + "\n\ncommands:\n";
  for (const Command& c : cmds)
    main_help += "  " + c.name + std::string(c.name.size() < 13 ? 13 - c.name.size() : 1, ' ') + c.brief + "\n";
  main_help += "\nRun '" + program + " COMMAND --help' for the options of a command. Reference: doc/ar3.md\n";
  if (argc < 2) return std::cerr << main_help, 2;
  const std::string name = argv[1];
  if (name == "--help" || name == "-h" || name == "help") return std::cout << main_help, 0;
  const Command* cmd = nullptr;
  for (const Command& c : cmds)
    if (c.name == name) cmd = &c;
  if (!cmd) {
    std::cerr << program << ": unknown command '" << name << "'\nTry '" << program
              << " --help' for the list of commands.\n";
    return 2;
  }
  for (int i = 2; i < argc && std::string(argv[i]) != "--"; ++i)
    if (std::string(argv[i]) == "--help" || std::string(argv[i]) == "-h") return std::cout << help_text(*cmd), 0;
  try {
    return cmd->run(parse(*cmd, argc, argv));
  } catch (const Request_error& e) {
    std::cerr << program << " " << cmd->name << ": " << e.what() << "\nTry '" << program << " " << cmd->name
              << " --help'.\n";
    return 2;
  } catch (const std::exception& e) {  // ar3::Error and anything else (bad_alloc...)
    std::cout.flush();
    std::string message = e.what();
    while (!message.empty() && message.back() == '\n') message.pop_back();
    std::cerr << program << ": error: " << message << "\n";
    return 1;
  }
}

}  // namespace ar3_cli

#endif
