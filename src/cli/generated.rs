//! Shell completions and the man pages, generated from the clap definitions, so neither can
//! drift from the options the binary takes; the lab's page lists its keys from the keymap.

use crate::error::{Error, Result};

/// The names a command line's arguments take besides files: built-in scenarios and lessons.
pub(crate) struct Names<'a> {
    pub(crate) scenarios: Vec<&'a str>,
    pub(crate) lessons: Vec<&'a str>,
}

/// The completion script of `shell` for the command line `cli` (`cll`): its commands and
/// options, and the built-in names where a scenario, a lesson or a command is named (files too,
/// where a file is taken).
pub(crate) fn completions(shell: clap_complete::Shell, cli: clap::Command, names: &Names) -> Result<String> {
    let lists = Lists {
        scenarios: names.scenarios.join(" "),
        lessons: names.lessons.join(" "),
        listed: format!("{} import", names.scenarios.join(" ")),
    };
    let cli = with_hints(cli);
    let fixed = fixed_positionals(&cli, &lists);
    let mut cli = with_pages(with_candidates(cli, &lists));
    let mut bytes = Vec::new();
    clap_complete::generate(shell, &mut cli, "cll", &mut bytes);
    let mut script = String::from_utf8(bytes).map_err(Error::not_text("the completion script is not text"))?;
    if shell == clap_complete::Shell::Fish {
        script += &fixed;
    }
    Ok(with_files_too(shell, script, &lists))
}

/// The options that name a file or a folder; every other option's value is a number, a
/// setting or a name, where no shell should offer files.
const FILE_OPTIONS: [&str; 9] = ["from", "out", "handout", "figures", "curves", "figure", "cast", "configs", "series"];

/// `cli`, every command's included, with each option's value hinted: a path where a file is
/// named, nothing to offer where a value is typed (`--set`, `--seed`, `--size` …). clap hints
/// neither, as every value is read as text, so the shells offered files everywhere.
fn with_hints(cli: clap::Command) -> clap::Command {
    let hinted = cli.mut_args(|a| {
        let typed = a.get_long().is_some() && a.get_action().takes_values() && a.get_possible_values().is_empty();
        match a.get_long() {
            Some(long) if typed && FILE_OPTIONS.contains(&long) => a.value_hint(clap::ValueHint::AnyPath),
            Some(_) if typed => a.value_hint(clap::ValueHint::Other),
            _ => a,
        }
    });
    hinted.mut_subcommands(with_hints)
}

/// fish lines for the commands' positional arguments of fixed values that are not built-in
/// names (`cll completions SHELL`): clap's fish script completes no positional argument.
fn fixed_positionals(cli: &clap::Command, lists: &Lists) -> String {
    let named: Vec<(&str, &str)> = places(lists).iter().map(|(c, a, _, _)| (*c, *a)).collect();
    let mut lines = String::new();
    for command in cli.get_subcommands() {
        for arg in command.get_positionals() {
            let values: Vec<String> = arg.get_possible_values().iter().map(|v| v.get_name().to_string()).collect();
            if values.is_empty() || named.contains(&(command.get_name(), arg.get_id().as_str())) {
                continue;
            }
            lines += &format!(
                "complete -c cll -n \"__fish_cll_using_subcommand {}\" -f -a \"{}\"\n",
                command.get_name(),
                values.join(" ")
            );
        }
    }
    lines
}

/// The names offered, space-separated as the scripts write them.
struct Lists {
    scenarios: String,
    lessons: String,
    /// What `cll scenarios` takes: a built-in, or `import`.
    listed: String,
}

/// Where names are offered: the command (`""`: `cll` itself), its argument, which names, and
/// whether a file is taken there too.
fn places(lists: &Lists) -> [(&'static str, &'static str, &str, bool); 8] {
    [
        ("", "scenario", &lists.scenarios, true),
        ("tui", "scenario", &lists.scenarios, true),
        ("run", "scenario", &lists.scenarios, true),
        ("batch", "scenario", &lists.scenarios, true),
        ("explain", "scenario", &lists.scenarios, true),
        ("sweep", "target", &lists.scenarios, true),
        ("walkthrough", "name", &lists.lessons, true),
        ("scenarios", "name", &lists.listed, false),
    ]
}

/// `cli` with `man`'s words as a tree of commands, the shape of `cli`'s own, so that each
/// word is completed from the names that may follow the words before it: `cll man check <Tab>`
/// offers `policies reference forgetting`, `cll man run <Tab>` nothing. Only the completions
/// see the tree; the parser reads the words as one list.
fn with_pages(cli: clap::Command) -> clap::Command {
    fn pages(cmd: &clap::Command) -> Vec<clap::Command> {
        cmd.get_subcommands()
            .map(|c| {
                let page = clap::Command::new(c.get_name().to_string()).disable_help_flag(true).subcommands(pages(c));
                match c.get_about() {
                    Some(about) => page.about(about.clone()),
                    None => page,
                }
            })
            .collect()
    }
    let tree = pages(&cli);
    // A new `man` in place of the parser's: zsh would take a first page for its list of words.
    cli.mut_subcommand("man", |man| {
        let pages = clap::Command::new("man").disable_help_subcommand(true).subcommands(tree);
        match man.get_about() {
            Some(about) => pages.about(about.clone()),
            None => pages,
        }
    })
}

/// `cli` with the built-in names as the possible values of the arguments that take them. Only
/// the completions see them: the parser takes any scenario or lesson file as well.
fn with_candidates(mut cli: clap::Command, lists: &Lists) -> clap::Command {
    for (command, arg, names, _) in places(lists) {
        let values: Vec<String> = names.split(' ').map(str::to_string).collect();
        let offer = |a: clap::Arg| a.value_parser(clap::builder::PossibleValuesParser::new(values));
        cli = if command.is_empty() {
            cli.mut_arg(arg, offer)
        } else {
            cli.mut_subcommand(command, |c| c.mut_arg(arg, offer))
        };
    }
    cli
}

/// The script with files offered beside the names where a file is taken: bash falls back to
/// file names by itself; zsh offers both; fish, whose script clap gives no positional
/// arguments, gets a line for each place.
fn with_files_too(shell: clap_complete::Shell, mut script: String, lists: &Lists) -> String {
    match shell {
        clap_complete::Shell::Zsh => {
            for names in [&lists.scenarios, &lists.lessons] {
                let both = format!(r#":{{_alternative "names:built-in:({names})" "files:file:_files"}}'"#);
                script = script.replace(&format!(":({names})'"), &both);
            }
            commands_or_a_scenario(&script, &lists.scenarios)
        }
        clap_complete::Shell::Fish => {
            for (command, _, names, files) in places(lists) {
                let when = if command.is_empty() {
                    "__fish_cll_needs_command".to_string()
                } else {
                    format!("__fish_cll_using_subcommand {command}")
                };
                let only = if files { "" } else { " -f" };
                script += &format!("complete -c cll -n \"{when}\"{only} -a \"{names}\"\n");
            }
            pages_in_fish(script)
        }
        _ => script,
    }
}

/// The fish script with `man`'s words offered as bash and zsh offer them: clap lists the
/// pages under `man` with `man` itself among them, and asks that none of them was seen yet, a
/// test the word `man` always fails; and no file is a page.
fn pages_in_fish(script: String) -> String {
    let unseen = "__fish_cll_using_subcommand man; and not __fish_seen_subcommand_from ";
    let mut out: String = script
        .lines()
        .map(|line| match line.split_once(unseen) {
            Some((before, after)) => {
                let (names, rest) = after.split_once('"').unwrap_or((after, ""));
                let others: Vec<&str> = names.split(' ').filter(|name| *name != "man").collect();
                format!("{before}{unseen}{}\"{rest}\n", others.join(" "))
            }
            None => format!("{line}\n"),
        })
        .collect();
    out += "complete -c cll -n \"__fish_cll_using_subcommand man\" -f\n";
    out
}

/// The zsh script with `cll`'s first word either a command or a scenario. clap writes the
/// optional scenario as a position of its own before the commands', so zsh took `run` in
/// `cll run uav-` for the scenario and completed the command's arguments as `cll`'s: one
/// position offers both, and the command is dispatched on from the first word.
fn commands_or_a_scenario(script: &str, scenarios: &str) -> String {
    let mut out = String::with_capacity(script.len());
    let mut lines = script.lines().peekable();
    let mut merged = false;
    while let Some(line) = lines.next() {
        let next = lines.peek().copied().unwrap_or_default();
        if !merged && line.starts_with("'::scenario -- ") && next == "\":: :_cll_commands\" \\" {
            lines.next();
            out.push_str(&format!(
                "\":: :{{_alternative 'commands:command:_cll_commands' 'names:built-in:({scenarios})' 'files:file:_files'}}\" \\\n"
            ));
            merged = true;
            continue;
        }
        out.push_str(line);
        out.push('\n');
    }
    if merged {
        // The command is now the first word the positions hold, not the second.
        for dispatch in ["words=($line[2] ", "cll-command-$line[2]:", "case $line[2] in"] {
            out = out.replacen(dispatch, &dispatch.replace("$line[2]", "$line[1]"), 1);
        }
    }
    out
}

/// The man page (roff, section 1) of `cll`, or of the command at `path` (`["check",
/// "policies"]`); a name that is no command is a usage error naming the closest.
pub(crate) fn man_page(cli: clap::Command, path: &[String]) -> Result<String> {
    let mut page = cli.disable_help_subcommand(true);
    page.build();
    for name in path {
        let names: Vec<String> = page.get_subcommands().map(|c| c.get_name().to_string()).collect();
        let Some(found) = page.find_subcommand(name).cloned() else {
            let shown = crate::text::one_line(name);
            let guess = crate::named::did_you_mean(name, names.iter().map(String::as_str)).map(|d| format!("; {d}"));
            let within = page.get_bin_name().unwrap_or("cll").to_string();
            return Err(Error::Usage(if names.is_empty() {
                format!("man: `{within}` has no commands, so no page {shown:?}")
            } else {
                format!(
                    "man: no command {shown:?} of `{within}`{} (commands: {})",
                    guess.unwrap_or_default(),
                    names.join(", ")
                )
            }));
        };
        page = found;
    }
    let keys = path.is_empty() || path == ["tui"] || path == ["walkthrough"];
    let actions = path == ["replay"];
    render(page, keys).map(|page| if actions { with_actions(&page) } else { page })
}

/// The replay page with its ACTIONS section before SEE ALSO or VERSION: every command a
/// script's body may hold, the list an unknown action's error points to.
fn with_actions(page: &str) -> String {
    let names: Vec<String> =
        crate::replay::script::body_commands().iter().map(|n| format!("\\fB{}\\fR", escape(n))).collect();
    let section = format!(
        ".SH ACTIONS\nThe commands of a script, after its header (each described in docs/lessons.md, \"Writing replay scripts\"):\n{}\n",
        names.join(", ")
    );
    match page.find(".SH VERSION") {
        Some(at) => format!("{}{section}{}", &page[..at], &page[at..]),
        None => format!("{page}{section}"),
    }
}

/// One page: clap_mangen's sections, with the lab's keys (on the pages of the commands that open it)
/// and, on a page with commands, where each command's own page comes from.
fn render(cmd: clap::Command, keys: bool) -> Result<String> {
    let mut bytes = Vec::new();
    sections(&cmd, keys, &mut bytes).map_err(Error::io("writing the man page"))?;
    let page = String::from_utf8(bytes).map_err(Error::not_text("the man page is not text"))?;
    // Each section rendered alone opens with the same two-line preamble: once is enough.
    let mut lines = page.lines();
    let preamble: Vec<&str> = lines.by_ref().take(2).collect();
    let rest: Vec<&str> = lines.filter(|l| !preamble.contains(l)).collect();
    Ok(preamble.into_iter().chain(rest).map(|l| format!("{l}\n")).collect())
}

fn sections(cmd: &clap::Command, keys: bool, bytes: &mut Vec<u8>) -> std::io::Result<()> {
    let man = clap_mangen::Man::new(cmd.clone()).source(format!("cll {}", env!("CARGO_PKG_VERSION")));
    man.render_title(bytes)?;
    man.render_name_section(bytes)?;
    man.render_synopsis_section(bytes)?;
    man.render_description_section(bytes)?;
    if cmd.get_arguments().any(|a| !a.is_hide_set()) {
        man.render_options_section(bytes)?;
    }
    if cmd.has_subcommands() {
        man.render_subcommands_section(bytes)?;
    }
    if keys {
        bytes.extend(keys_section().into_bytes());
    }
    let display = cmd.get_display_name().unwrap_or(cmd.get_name());
    let sees: Vec<String> = cmd
        .get_subcommands()
        .filter(|c| !c.is_hide_set())
        .map(|c| escape(&format!("{display}-{}(1)", c.get_name())))
        .collect();
    if !sees.is_empty() {
        let path = cmd.get_bin_name().unwrap_or(cmd.get_name());
        let words: String = path.split(' ').skip(1).map(|w| format!("{w} ")).collect();
        let how = format!("Each is printed by \\fBcll man {}COMMAND\\fR.", escape(&words));
        bytes.extend(format!(".SH \"SEE ALSO\"\n{}\n.PP\n{how}\n", sees.join(", ")).into_bytes());
    }
    if cmd.get_version().is_some() {
        man.render_version_section(bytes)?;
    }
    Ok(())
}

/// The KEYS section: every binding of the keymap, in the order the lab's help lists them.
fn keys_section() -> String {
    let mut roff = String::from(".SH KEYS\nIn the lab (\\fBcll\\fR, \\fBcll tui\\fR, \\fBcll walkthrough\\fR):\n");
    for (keys, what) in crate::ui::keymap::listing() {
        roff.push_str(&format!(".TP\n\\fB{}\\fR\n{}\n", escape(keys), escape(what)));
    }
    roff.push_str(
        ".PP\nIn a prompt (\\fBg\\fR, \\fB/\\fR, \\fBG\\fR): Enter submits, Backspace deletes, Esc cancels.\n",
    );
    roff
}

/// Text as roff shows it literally: backslashes and dashes escaped, no line taken for a request.
fn escape(text: &str) -> String {
    let escaped = text.replace('\\', "\\e").replace('-', "\\-");
    if escaped.starts_with(['.', '\'']) { format!("\\&{escaped}") } else { escaped }
}
