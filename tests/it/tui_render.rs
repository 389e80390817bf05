//! Snapshots of the lab's screens and panels, drawn into ratatui's `TestBackend` (kept in the
//! top-level `snapshots/`), with a few facts about them asserted outright.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use cll_lab::scenario::{LearnerKind, Overrides};
use cll_lab::ui::{self, Action, App, Budget, MemoryChoice, Panel, ViewModel, render};
use ratatui::Terminal;
use ratatui::backend::TestBackend;
use ratatui::buffer::Buffer;
use ratatui::layout::Rect;

/// The two screen sizes every whole-screen state is drawn at.
const SIZES: [(u16, u16); 2] = [(80, 24), (160, 48)];

fn settings() -> insta::Settings {
    let mut s = insta::Settings::clone_current();
    s.set_snapshot_path(concat!(env!("CARGO_MANIFEST_DIR"), "/snapshots"));
    s.set_omit_expression(true);
    s.set_prepend_module_to_snapshot(false);
    s
}

fn overrides(learner: Option<LearnerKind>, episodes: Option<u64>) -> Overrides {
    Overrides { seed: Some(1), learner, memory: None, episodes, profile: None, set: Vec::new(), limits: None }
}

/// A headless lab over `scenario`, colours off.
fn app(scenario: &str, overrides: &Overrides, memory: Option<MemoryChoice>) -> App {
    let labs = ui::open_labs(&cll_lab::scenario::Registry::builtin(), scenario, overrides, memory).unwrap();
    App::new(labs, Budget::Unlimited { episodes_per_tick: 10 }).with_color(false)
}

fn apply(app: &mut App, actions: &[Action]) {
    for &action in actions {
        app.update(action);
    }
}

fn repeat(action: Action, n: usize) -> Vec<Action> {
    vec![action; n]
}

/// The whole screen at `w`×`h`.
fn screen(app: &App, w: u16, h: u16) -> Terminal<TestBackend> {
    let mut app = app.clone();
    app.update(Action::Resize(w, h));
    let vm = ViewModel::build(&app);
    let mut terminal = Terminal::new(TestBackend::new(w, h)).unwrap();
    terminal.draw(|f| render::draw(f, &vm)).unwrap();
    terminal
}

/// One panel of run `run` alone, filling a `w`×`h` terminal.
fn panel(app: &App, which: Panel, run: usize, w: u16, h: u16) -> Terminal<TestBackend> {
    let vm = ViewModel::build(app);
    let mut terminal = Terminal::new(TestBackend::new(w, h)).unwrap();
    terminal.draw(|f| render::draw_panel(f, Rect::new(0, 0, w, h), &vm, which, run)).unwrap();
    terminal
}

/// The buffer's rows as plain text (wide symbols keep their one cell; their shadow cells are
/// skipped).
fn rows(buffer: &Buffer) -> Vec<String> {
    let width = buffer.area.width as usize;
    buffer.content().chunks(width).map(|row| row.iter().map(|c| c.symbol()).collect()).collect()
}

fn text(terminal: &Terminal<TestBackend>) -> String {
    format!("{}", terminal.backend())
}

/// Snapshots the state at both sizes as `tui_<name>_<W>x<H>`.
fn snap_both(name: &str, app: &App) {
    for (w, h) in SIZES {
        let terminal = screen(app, w, h);
        insta::assert_snapshot!(format!("tui_{name}_{w}x{h}"), text(&terminal));
    }
}

fn panel_slug(which: Panel) -> &'static str {
    match which {
        Panel::World => "world",
        Panel::Agents => "agents",
        Panel::WorkingMemory => "working-memory",
        Panel::LongTermMemory => "long-term-memory",
        Panel::LayerEnds => "layer-ends",
        Panel::Scores => "scores",
    }
}

/// Every panel, as the lab lists them: a new one is drawn alone and its title looked for
/// without a list here to keep up.
const ALL_PANELS: [Panel; ui::layout::PANELS.len()] = ui::layout::PANELS;

// ---------------------------------------------------------------------------------------------
// Whole screens

#[test]
fn lotz_8_ll_after_each_layer() {
    settings().bind(|| {
        let mut app = app("lotz-8", &overrides(None, None), None);
        for layer in 1..=3 {
            app.update(Action::FinishLayer);
            snap_both(&format!("lotz-8_ll_after-layer-{layer}"), &app);
        }
        assert!(app.all_finished());
    });
}

#[test]
fn uav_quick_ea_cll_mid_episode_and_layer_ends() {
    settings().bind(|| {
        let mut app = app("uav-quick", &overrides(None, Some(6)), None);
        apply(&mut app, &[Action::FinishEpisode]);
        apply(&mut app, &repeat(Action::Step, 17));
        assert_eq!(app.lead().moment().episode, 1);
        assert_eq!(app.lead().moment().time_step, 17);
        snap_both("uav-quick_ea-cll_mid-episode-2_t17", &app);
        for layer in 1..=3 {
            app.update(Action::FinishLayer);
            snap_both(&format!("uav-quick_ea-cll_after-layer-{layer}"), &app);
        }
        assert!(app.all_finished());
    });
}

#[test]
fn uav_quick_q_learning() {
    settings().bind(|| {
        let mut app = app("uav-quick", &overrides(Some(LearnerKind::Q), Some(6)), None);
        app.update(Action::FinishLayer);
        snap_both("uav-quick_q-cll_after-layer-1", &app);
        apply(&mut app, &[Action::Jump(9)]);
        apply(&mut app, &repeat(Action::Step, 40));
        assert_eq!(app.lead().position().layer, 1);
        assert_eq!(app.lead().moment().time_step, 40);
        snap_both("uav-quick_q-cll_mid-layer-2", &app);
    });
}

#[test]
fn memory_both_side_by_side() {
    settings().bind(|| {
        let mut uav = app("uav-quick", &overrides(None, Some(6)), Some(MemoryChoice::Both));
        apply(&mut uav, &[Action::FinishLayer, Action::FinishLayer]);
        snap_both("uav-quick_both_after-layer-2", &uav);

        let mut lotz = app("lotz-8", &overrides(None, None), Some(MemoryChoice::Both));
        apply(&mut lotz, &[Action::FinishLayer, Action::FinishLayer, Action::FinishLayer]);
        snap_both("lotz-8_both_after-layer-3", &lotz);
    });
}

#[test]
fn help_overlay() {
    settings().bind(|| {
        let mut app = app("uav-quick", &overrides(None, Some(6)), None);
        apply(&mut app, &[Action::FinishLayer, Action::Help]);
        snap_both("uav-quick_ea-cll_help", &app);
        let (w, h) = SIZES[0];
        let all = rows(screen(&app, w, h).backend().buffer()).join("\n");
        assert!(all.contains("Help 1–21 of") && all.contains("Home/End scroll"), "{all}");
        assert!(all.contains("finish the layer"), "{all}");
        // At 80×24 `?` turns a page: the legends of the marks, the inspector's columns, the causes.
        app.update(Action::Help);
        let page = screen(&app, w, h);
        insta::assert_snapshot!("tui_uav-quick_ea-cll_help-legend_80x24", text(&page));
        let all = rows(page.backend().buffer()).join("\n");
        assert!(all.contains("Help 22–") && all.contains("Scores:") && all.contains("more below"), "{all}");
        app.update(Action::Help);
        let all = rows(screen(&app, w, h).backend().buffer()).join("\n");
        for word in ["alone", "visits", "at ep", "mutation", "q_update", "first_visit", "given"] {
            assert!(all.contains(word), "{word}: {all}");
        }
        assert!(!all.contains("more below"), "{all}");
        app.update(Action::Help);
        assert!(!app.help_open(), "? on the last page closes the help");
    });
}

/// At 80×24 the help scrolls with the keys every panel scrolls with — a line (j/k, arrows), a
/// page (PgUp/PgDn), to either end (Home/End) — says so, and marks how much is below; at
/// either end it stays open.
#[test]
fn the_help_scrolls_at_80x24() {
    let _guard = settings().bind_to_scope();
    let mut app = app("uav-quick", &overrides(None, Some(6)), None);
    apply(&mut app, &[Action::FinishLayer, Action::Resize(80, 24), Action::Help, Action::ScrollUp]);
    let top = rows(screen(&app, 80, 24).backend().buffer()).join("\n");
    insta::assert_snapshot!("tui_uav-quick_ea-cll_help-top_80x24", top);
    assert!(top.contains("j/k PgUp/PgDn Home/End scroll") && top.contains("more below"), "{top}");
    // Three lines down: the first three lines are gone, the fourth is on top.
    let first_lines: Vec<String> = rows(screen(&app, 80, 24).backend().buffer())[2..6].to_vec();
    apply(&mut app, &repeat(Action::ScrollDown, 3));
    let scrolled = rows(screen(&app, 80, 24).backend().buffer());
    insta::assert_snapshot!("tui_uav-quick_ea-cll_help-scrolled-3_80x24", scrolled.join("\n"));
    assert!(scrolled.join("\n").contains("Help 4–24 of"), "{scrolled:#?}");
    assert_eq!(scrolled[2], first_lines[3], "a line at a time");
    let extent = app.help_extent();
    apply(&mut app, &[Action::ScrollBottom, Action::ScrollDown, Action::PageDown]);
    assert!(app.help_open(), "scrolling past the end keeps the help open");
    assert_eq!(app.help_top(), extent.last_top());
    let bottom = rows(screen(&app, 80, 24).backend().buffer()).join("\n");
    insta::assert_snapshot!("tui_uav-quick_ea-cll_help-bottom_80x24", bottom);
    assert!(!bottom.contains("more below"), "{bottom}");
    for word in ["11/2500 seen", "LO*TZ", "0.81~", "1 step/f", "1:1×5", "given the scenario"] {
        let mut a = app.clone();
        let shown = (0..extent.lines).any(|_| {
            let page = rows(screen(&a, 80, 24).backend().buffer()).join("\n");
            a.update(Action::ScrollUp);
            page.contains(word)
        });
        assert!(shown, "{word} on no page of the help at 80x24");
    }
    apply(&mut app, &[Action::PageUp, Action::ScrollUp]);
    assert_eq!(app.help_top(), extent.last_top() - extent.page.min(extent.last_top()) - 1);
    apply(&mut app, &[Action::ScrollTop]);
    assert_eq!(app.help_top(), 0);
    assert!(app.help_open());
}

/// Every Agents row reads apart from the others at 80×24, a cut state keeping its id, and the
/// header says which moment each column is.
#[test]
fn agents_rows_are_unique_at_80x24() {
    let _guard = settings().bind_to_scope();
    for (scenario, layers) in [("uav-quick", 2), ("lotz-8", 3)] {
        let mut app = app(scenario, &overrides(None, Some(6)), None);
        apply(&mut app, &repeat(Action::FinishLayer, layers));
        let agents = rows(panel(&app, Panel::Agents, 0, 48, 7).backend().buffer());
        let screen_rows = rows(screen(&app, 80, 24).backend().buffer());
        let top = screen_rows.iter().position(|l| l.contains("Agents")).unwrap();
        let from = column_of(&screen_rows, top, "Agents");
        let n = app.lead().snapshot().info.agents();
        let header: String = screen_rows[top + 1].chars().skip(from).collect();
        assert!(header.contains("state before") && header.contains("→ action"), "{header}");
        let shown: Vec<String> = (0..n).map(|i| screen_rows[top + 2 + i].chars().skip(from).collect()).collect();
        let unique: std::collections::BTreeSet<&String> = shown.iter().collect();
        assert_eq!(unique.len(), n, "{scenario}: rows alike in {shown:#?}");
        insta::assert_snapshot!(format!("tui_{scenario}_agents_80x24"), agents.join("\n"));
    }
}

/// At 160×48 the help is one page: the bindings, the marks and the inspector's legend, and `?`
/// closes it.
#[test]
fn the_help_is_one_page_at_160x48() {
    let mut app = app("uav-quick", &overrides(None, Some(6)), None);
    apply(&mut app, &[Action::Resize(160, 48), Action::Help]);
    let all = rows(screen(&app, 160, 48).backend().buffer()).join("\n");
    for word in ["Help · ? or Esc closes", "finish the layer", "r random", "averaging", "given the scenario"] {
        assert!(all.contains(word), "{word}: {all}");
    }
    app.update(Action::Help);
    assert!(!app.help_open());
}

#[test]
fn too_small_terminal() {
    settings().bind(|| {
        let mut app = app("lotz-8", &overrides(None, None), None);
        app.update(Action::FinishLayer);
        let terminal = screen(&app, 50, 15);
        insta::assert_snapshot!("tui_lotz-8_ll_too-small_50x15", text(&terminal));
        let all = rows(terminal.backend().buffer()).join("");
        assert!(all.contains("50×15"), "{all}");
        assert!(all.contains("60×18"), "{all}");
    });
}

// ---------------------------------------------------------------------------------------------
// Facts asserted outright

/// Every panel's title appears, at both sizes, for a UAV and a LO*TZ run.
#[test]
fn the_six_panel_titles_appear() {
    for scenario in ["uav-quick", "lotz-8"] {
        let mut app = app(scenario, &overrides(None, Some(6)), None);
        app.update(Action::FinishLayer);
        for (w, h) in SIZES {
            let all = rows(screen(&app, w, h).backend().buffer()).join("\n");
            for p in ALL_PANELS {
                assert!(all.contains(p.title()), "{scenario} {w}x{h}: no title {:?} in\n{all}", p.title());
            }
        }
    }
}

#[test]
fn the_status_bar_shows_the_seed_and_the_episode() {
    let mut app = app("uav-quick", &Overrides { seed: Some(7), ..overrides(None, Some(6)) }, None);
    apply(&mut app, &[Action::FinishEpisode, Action::FinishEpisode, Action::Step]);
    for (w, h) in SIZES {
        let lines = rows(screen(&app, w, h).backend().buffer());
        let bar = lines.last().unwrap();
        assert!(bar.contains("uav-quick"), "{bar}");
        assert!(bar.contains("seed 7"), "{bar}");
        assert!(bar.contains("ep 2/18 t 1/35"), "{bar}");
        assert!(bar.contains("L1/3 ep 2/18 t 1/35"), "{bar}");
        assert!(bar.contains("L1/3"), "{bar}");
    }
    // Both runs of `--memory both` share the bar.
    let mut both = app_both();
    both.update(Action::FinishEpisode);
    let lines = rows(screen(&both, 160, 48).backend().buffer());
    let bar = lines.last().unwrap();
    assert!(bar.contains("ll | cll"), "{bar}");
    assert!(bar.contains("seed 1"), "{bar}");
    assert!(bar.contains("after ep 0 of 18"), "{bar}");
}

fn app_both() -> App {
    app("uav-quick", &overrides(None, Some(6)), Some(MemoryChoice::Both))
}

#[test]
fn a_control_character_in_a_scenario_name_never_reaches_the_terminal() {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/uav-quick.json")).unwrap();
    let mut scenario: serde_json::Value = serde_json::from_str(&text).unwrap();
    scenario["name"] = serde_json::Value::String("evil\u{1b}[2J\u{7}".into());
    for layer in scenario["layers"].as_array_mut().unwrap() {
        layer["episodes"] = serde_json::Value::from(2);
        layer["name"] = serde_json::Value::String("bad\u{1b}]0;title\u{7}layer".into());
    }
    let dir = std::env::temp_dir().join(format!("cll-tui-render-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("evil.json");
    std::fs::write(&path, serde_json::to_string_pretty(&scenario).unwrap()).unwrap();

    let labs =
        ui::open_labs(&cll_lab::scenario::Registry::builtin(), path.to_str().unwrap(), &Overrides::default(), None)
            .unwrap();
    let mut app = App::new(labs, Budget::Unlimited { episodes_per_tick: 10 }).with_color(false);
    apply(&mut app, &[Action::FinishEpisode, Action::Step]);
    for (w, h) in SIZES {
        let terminal = screen(&app, w, h);
        let buffer = terminal.backend().buffer();
        for cell in buffer.content() {
            assert!(!cell.symbol().chars().any(char::is_control), "control character {:?} in a cell", cell.symbol());
        }
        let all = rows(buffer).join("\n");
        assert!(!all.contains('\u{1b}'));
        assert!(all.contains("evil?[2J?"), "{all}");
    }
    // Each panel alone, too.
    for p in ALL_PANELS {
        let terminal = panel(&app, p, 0, 60, 16);
        assert!(!rows(terminal.backend().buffer()).concat().chars().any(char::is_control), "{p:?}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

// ---------------------------------------------------------------------------------------------
// Every panel alone

#[test]
fn uav_panels_alone_after_two_layers() {
    settings().bind(|| {
        let mut app = app("uav-quick", &overrides(None, Some(6)), None);
        apply(&mut app, &[Action::FinishLayer, Action::FinishLayer]);
        for p in ALL_PANELS {
            let terminal = panel(&app, p, 0, 60, 16);
            insta::assert_snapshot!(
                format!("tui_uav-quick_ea-cll_panel-{}_after-layer-2_60x16", panel_slug(p)),
                text(&terminal)
            );
        }
        // 50×50 cells in a 50×25 inner area (one line of it the legend): one character a cell
        // across, scaled down the rows.
        let terminal = panel(&app, Panel::World, 0, 52, 27);
        insta::assert_snapshot!("tui_uav-quick_ea-cll_panel-world_after-layer-2_52x27", text(&terminal));
        // Tall enough for one character a cell both ways.
        let terminal = panel(&app, Panel::World, 0, 52, 53);
        insta::assert_snapshot!("tui_uav-quick_ea-cll_panel-world_after-layer-2_52x53", text(&terminal));
    });
}

#[test]
fn lotz_panels_alone() {
    settings().bind(|| {
        let mut app = app("lotz-8", &overrides(None, None), Some(MemoryChoice::Cll));
        apply(&mut app, &[Action::FinishLayer, Action::FinishLayer, Action::FinishEpisode, Action::Step]);
        apply(&mut app, &repeat(Action::Step, 4));
        for p in ALL_PANELS {
            let terminal = panel(&app, p, 0, 60, 16);
            insta::assert_snapshot!(format!("tui_lotz-8_cll_panel-{}_layer-3_60x16", panel_slug(p)), text(&terminal));
        }
    });
}

// ---------------------------------------------------------------------------------------------
// Layout facts found while reviewing the snapshots

/// The text of the columns `from..` of `lines` from row `top` down, up to `height` rows.
fn region(lines: &[String], top: usize, height: usize, from: usize) -> String {
    lines.iter().skip(top).take(height).map(|l| l.chars().skip(from).collect::<String>()).collect::<Vec<_>>().join("\n")
}

/// The column where `title` starts on row `row`.
fn column_of(lines: &[String], row: usize, title: &str) -> usize {
    let line = &lines[row];
    let byte = line.find(title).unwrap_or_else(|| panic!("no {title:?} in {line:?}"));
    line[..byte].chars().count()
}

#[test]
fn layer_ends_show_every_layer_end_at_80x24() {
    for scenario in ["uav-quick", "lotz-8"] {
        let mut app = app(scenario, &overrides(None, Some(6)), None);
        apply(&mut app, &[Action::FinishLayer, Action::FinishLayer, Action::FinishLayer]);
        assert_eq!(ViewModel::build(&app).sides[0].layer_ends.headers, ["L1", "L2", "L3"]);
        let lines = rows(screen(&app, 80, 24).backend().buffer());
        let top = lines.iter().position(|l| l.contains("Layer ends")).unwrap();
        let from = column_of(&lines, top, "Layer ends");
        let panel = region(&lines, top, 24 - top - 1, from);
        assert!(panel.contains("L3"), "{scenario}: no L3 column in\n{panel}");
    }
}

#[test]
fn the_status_bar_keeps_the_help_hint_at_80x24() {
    let mut app = app("uav-quick", &overrides(None, Some(6)), None);
    apply(&mut app, &[Action::FinishEpisode, Action::Step]);
    let lines = rows(screen(&app, 80, 24).backend().buffer());
    let bar = lines.last().unwrap();
    assert!(bar.contains("? help"), "{bar}");
}

/// The whole help, its last legend line included, fits the default screen: its second page has
/// the legends. (It did not at first: one binding a line made it 25 rows; src/ui then switched
/// to two columns on short screens, and the legends go on a page of their own.)
#[test]
fn the_help_overlay_fits_80x24() {
    let mut app = app("uav-quick", &overrides(None, Some(6)), None);
    app.update(Action::Help);
    let all = rows(screen(&app, 80, 24).backend().buffer()).join("\n");
    assert!(all.contains("PgUp"), "{all}");
    assert!(all.contains("walkthrough: go to step N"), "{all}");
    assert!(all.contains("Help"), "{all}");
    assert!(all.lines().last().unwrap().contains("seed 1"), "{all}");
    app.update(Action::Help);
    let all = rows(screen(&app, 80, 24).backend().buffer()).join("\n");
    assert!(all.contains("Panels: ● focused"), "{all}");
    app.update(Action::ScrollBottom);
    let all = rows(screen(&app, 80, 24).backend().buffer()).join("\n");
    assert!(all.contains("given the scenario's start policy"), "{all}");
    // The status bar is not covered.
    assert!(all.lines().last().unwrap().contains("seed 1"), "{all}");
}

/// Whether some border cell is bold: with colours off, only the focused panel's border is.
fn focused_border_shown(terminal: &Terminal<TestBackend>) -> bool {
    terminal.backend().buffer().content().iter().any(|c| {
        ["┌", "┐", "└", "┘", "─", "│"].contains(&c.symbol()) && c.modifier.contains(ratatui::style::Modifier::BOLD)
    })
}

#[test]
fn the_focused_panel_is_marked_on_the_single_run_screen() {
    let mut app = app("uav-quick", &overrides(None, Some(6)), None);
    app.update(Action::FinishLayer);
    for _ in 0..ALL_PANELS.len() {
        for (w, h) in SIZES {
            assert!(focused_border_shown(&screen(&app, w, h)), "{:?} at {w}x{h}", app.focus());
        }
        app.update(Action::FocusNext);
    }
}

#[test]
fn in_compare_mode_the_focus_never_lands_on_a_hidden_panel() {
    for (w, h) in SIZES {
        let mut app = app_both();
        apply(&mut app, &[Action::FinishLayer, Action::Resize(w, h)]);
        let mut visited = std::collections::BTreeSet::new();
        for _ in 0..ALL_PANELS.len() {
            visited.insert(app.focus());
            assert!(focused_border_shown(&screen(&app, w, h)), "focus {:?} not on screen at {w}x{h}", app.focus());
            app.update(Action::FocusNext);
        }
        // World, Scores and both memories always; Layer ends too on a tall screen.
        assert!(visited.len() >= 4, "{w}x{h}: {visited:?}");
        assert_eq!(visited.contains(&Panel::LayerEnds), h > 40, "{w}x{h}: {visited:?}");
    }
}

#[test]
fn one_scroll_up_from_the_end_of_a_wide_long_term_memory_moves_it() {
    let mut app = app("uav-quick", &overrides(None, Some(6)), None);
    apply(&mut app, &[Action::FinishLayer, Action::FinishLayer]);
    while app.focus() != Panel::LongTermMemory {
        app.update(Action::FocusNext);
    }
    apply(&mut app, &repeat(Action::ScrollDown, 500));
    let end = text(&panel(&app, Panel::LongTermMemory, 0, 60, 16));
    app.update(Action::ScrollUp);
    let up = text(&panel(&app, Panel::LongTermMemory, 0, 60, 16));
    assert_ne!(end, up, "one ScrollUp from the end did not move the panel:\n{up}");
}

#[test]
fn episode_axis_labels_are_whole_numbers() {
    let mut app = app("lotz-8", &overrides(None, None), None);
    apply(&mut app, &[Action::FinishLayer, Action::FinishLayer]);
    let all = rows(panel(&app, Panel::Scores, 0, 60, 16).backend().buffer()).join("\n");
    let axis = all.lines().find(|l| l.contains("episodes")).unwrap();
    assert!(!axis.chars().any(|c| c == '.'), "{axis}");
}

#[test]
fn a_tie_of_greedy_q_actions_stays_marked_in_working_memory() {
    let mut app = app("uav-quick", &overrides(Some(LearnerKind::Q), Some(6)), None);
    app.update(Action::FinishLayer);
    let vm = ViewModel::build(&app);
    let ties: Vec<String> =
        vm.sides[0].working.pairs.iter().filter(|p| p.action.contains('+')).map(|p| p.action.clone()).collect();
    assert!(!ties.is_empty());
    let shown = rows(panel(&app, Panel::WorkingMemory, 0, 60, 40).backend().buffer()).join("\n");
    for tie in &ties {
        assert!(shown.contains(tie.as_str()), "{tie:?} not shown in\n{shown}");
    }
}

/// `label` as `row` shows it: in full, or cut and marked with `…`. Returns a complaint otherwise.
fn cut_without_mark(row: &str, label: &str) -> Option<String> {
    let chars: Vec<char> = label.chars().collect();
    let shown = (1..=chars.len()).rev().find(|&k| row.contains(&chars[..k].iter().collect::<String>()))?;
    if shown == chars.len() {
        return None;
    }
    let prefix: String = chars[..shown].iter().collect();
    let after = row[row.find(&prefix)? + prefix.len()..].chars().next();
    (after != Some('…')).then(|| format!("{label:?} is cut to {prefix:?} with no mark in {row:?}"))
}

/// A state label cut to fit must not read as another label (`buf≥10` as `buf≥1`, `airborne depot
/// >90%` as the state `airborne depot`).
#[test]
fn a_cut_state_label_is_marked_at_80x24() {
    let mut app = app("uav-quick", &overrides(None, Some(6)), None);
    apply(&mut app, &[Action::FinishLayer, Action::FinishLayer]);
    let vm = ViewModel::build(&app);
    let lines = rows(screen(&app, 80, 24).backend().buffer());
    let mut complaints = Vec::new();
    // The Agents panel's rows start on the second line, the Working memory's below the middle.
    for (i, agent) in vm.sides[0].agents.rows.iter().enumerate() {
        let top = lines.iter().position(|l| l.contains("Agents")).unwrap();
        let from = column_of(&lines, top, "Agents");
        // Below the header line.
        let row: String = lines[top + 2 + i].chars().skip(from).collect();
        complaints.extend(cut_without_mark(&row, &agent.state));
    }
    let top = lines.iter().position(|l| l.contains("Working memory")).unwrap();
    let to = column_of(&lines, top, "Long-term memory");
    for (i, pair) in vm.sides[0].working.pairs.iter().enumerate().take(7) {
        let row: String = lines[top + 1 + i].chars().take(to).collect();
        complaints.extend(cut_without_mark(&row, &pair.label));
    }
    assert!(complaints.is_empty(), "{complaints:#?}");
}

/// The inspector's three moments of one event, the title naming each: on a finished run it
/// opens at the lowest point, `m` goes to the onset, then to the lab's moment when it opened.
#[test]
fn the_inspector_at_each_moment_of_an_event() {
    let _guard = settings().bind_to_scope();
    let mut lotz =
        app("lotz-8", &Overrides { memory: Some(cll_lab::scenario::MemoryKind::Ll), ..overrides(None, None) }, None);
    let end = lotz.lead().setup().total_episodes();
    apply(&mut lotz, &[Action::Jump(end), Action::Events, Action::Select]);
    snap_both("lotz-8_ll_inspector-lowest", &lotz);
    apply(&mut lotz, &[Action::EventMoment]);
    snap_both("lotz-8_ll_inspector-onset", &lotz);
    apply(&mut lotz, &[Action::EventMoment]);
    snap_both("lotz-8_ll_inspector-now", &lotz);
}

/// The overlays that explain forgetting, and the memory panels filtered, searched and with a
/// selected row, at both sizes.
#[test]
fn explaining_overlays() {
    let _guard = settings().bind_to_scope();
    let mut lotz =
        app("lotz-8", &Overrides { memory: Some(cll_lab::scenario::MemoryKind::Ll), ..overrides(None, None) }, None);
    apply(&mut lotz, &[Action::NextEvent]);
    apply(&mut lotz, &[Action::Events]);
    snap_both("lotz-8_ll_event-list", &lotz);
    apply(&mut lotz, &[Action::Select]);
    snap_both("lotz-8_ll_inspector", &lotz);
    apply(&mut lotz, &[Action::Select]);
    snap_both("lotz-8_ll_pair-history", &lotz);
    // Closing the history and the inspector leaves the event's rows selected in the panels.
    apply(&mut lotz, &[Action::Close, Action::ScrollDown, Action::Close]);
    snap_both("lotz-8_ll_after-inspecting", &lotz);

    let mut uav = app("uav-quick", &overrides(Some(LearnerKind::Q), Some(40)), None);
    apply(&mut uav, &[Action::FinishLayer]);
    apply(&mut uav, &repeat(Action::FinishEpisode, 5));
    while uav.focus() != Panel::WorkingMemory {
        uav.update(Action::FocusNext);
    }
    apply(&mut uav, &[Action::MemoryFilter]);
    apply(&mut uav, &repeat(Action::ScrollDown, 3));
    snap_both("uav-quick_q_changed-rows-selected", &uav);
    apply(&mut uav, &[Action::MemoryFilter, Action::MemoryFilter, Action::MemoryFilter, Action::Search]);
    for c in "low".chars() {
        uav.update(Action::PromptChar(c));
    }
    apply(&mut uav, &[Action::PromptSubmit]);
    snap_both("uav-quick_q_search-low", &uav);
}

/// The inspector of a UAV event names each state once: its cell leads with the id and, cut on a
/// narrow screen, ends in `…` (it printed `#112 airborn…#112` at 80×24).
#[test]
fn the_inspector_names_a_uav_state_once_at_both_sizes() {
    let _guard = settings().bind_to_scope();
    let mut uav = app("uav-quick", &overrides(Some(LearnerKind::Q), Some(300)), None);
    uav.update(Action::NextEvent);
    while uav.goal().is_some() {
        uav.update(Action::Tick);
    }
    uav.update(Action::Inspect);
    let Some(ui::app::Overlay::Inspect { explained, .. }) = uav.overlays().last() else {
        panic!("no inspector: {:?} {:?}", uav.notice(), uav.overlays())
    };
    assert!(!explained.pairs.is_empty(), "{explained:?}");
    let ids: Vec<String> = explained.pairs.iter().map(|p| format!("#{}", p.state)).collect();
    snap_both("uav-quick_q_inspector", &uav);
    for (w, h) in SIZES {
        let lines = rows(screen(&uav, w, h).backend().buffer());
        let mut seen = 0;
        for line in &lines {
            for id in &ids {
                let at =
                    |s: &str| s.match_indices(&format!("{id} ")).count() + s.match_indices(&format!("{id}…")).count();
                assert!(at(line) <= 1, "{id} twice at {w}x{h}: {line}");
                if line.contains(&format!("{id} ")) {
                    seen += 1;
                }
            }
        }
        assert!(seen >= ids.len().min(5), "{seen} of {} ids at {w}x{h}:\n{}", ids.len(), lines.join("\n"));
    }
}

// ---- the forgetting atlas (`cll tui --from BATCH…` without `--run`) ----

/// A batch of 20 lotz-20 EA runs of `memory` (base seed 1), made by `cll batch` in a folder of
/// its own.
fn lotz20_batch(memory: &str, tag: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("cll-atlas-render-{tag}-{memory}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("b.jsonl");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_cll"))
        .args(["batch", "lotz-20", "--runs", "20", "--learner", "ea", "--memory", memory, "--out"])
        .arg(&file)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    file
}

/// The atlas of `file`'s runs (subtask lo, every layer, at the lowest point), its files named
/// as `b.jsonl` so that frames do not depend on where the batch was made.
fn lotz20_atlas(memory: &str, tag: &str) -> (cll_lab::experiment::atlas::Heading, cll_lab::experiment::atlas::Atlas) {
    use cll_lab::experiment::{atlas, explain::At};
    let file = lotz20_batch(memory, tag);
    let (records, _) = cll_lab::experiment::record::read_records(&[file.to_str().unwrap().to_string()], false).unwrap();
    let request = atlas::Request { subtask: None, layer: None, at: At::Lowest, threads: Some(1), ..Default::default() };
    let prepared = atlas::prepare(&cll_lab::scenario::Registry::builtin(), &records, &request).unwrap();
    let mut built = prepared.build(&mut |_, _, _, _| {}, &std::sync::atomic::AtomicBool::new(false)).unwrap();
    std::fs::remove_dir_all(file.parent().unwrap()).unwrap();
    for s in &mut built.states {
        s.strongest.source.file = "b.jsonl".into();
    }
    (prepared.heading().clone(), built)
}

fn atlas_screen(screen: &ui::atlas::AtlasScreen, w: u16, h: u16) -> Terminal<TestBackend> {
    let mut screen = screen.clone();
    screen.update(ui::atlas::AtlasAction::Resize(w, h));
    let view = ui::atlas::view::AtlasView::build(&screen);
    let mut terminal = Terminal::new(TestBackend::new(w, h)).unwrap();
    terminal.draw(|f| ui::atlas::view::draw(f, &view)).unwrap();
    terminal
}

fn snap_atlas(name: &str, screen: &ui::atlas::AtlasScreen) {
    for (w, h) in SIZES {
        insta::assert_snapshot!(format!("tui_atlas_{name}_{w}x{h}"), text(&atlas_screen(screen, w, h)));
    }
}

/// While the atlas computes, the screen says how far it is at once, with an ETA, and takes keys.
#[test]
fn the_atlas_screen_while_it_computes() {
    let (heading, _) = lotz20_atlas("ll", "computing");
    let mut screen = ui::atlas::AtlasScreen::new(heading).with_color(false);
    let first = text(&atlas_screen(&screen, 80, 24));
    assert!(first.contains("atlas: run 1 of 20, 0 done"), "{first}");
    screen.update(ui::atlas::AtlasAction::Progress { done: 2, total: 20, seconds: 4.0 });
    // Keys are answered meanwhile: help opens, Enter says the atlas is not there yet.
    screen.update(ui::atlas::AtlasAction::Open);
    assert_eq!(screen.open_request(), None);
    assert!(screen.notice().unwrap().contains("still being computed"));
    settings().bind(|| snap_atlas("computing", &screen));
    let frame = text(&atlas_screen(&screen, 80, 24));
    assert!(frame.contains("atlas: run 3 of 20, 2 done · 4 s · ETA 36 s"), "{frame}");
    screen.update(ui::atlas::AtlasAction::Help);
    let help = text(&atlas_screen(&screen, 80, 24));
    assert!(help.contains("Atlas help") && help.contains("in set: runs with it"), "{help}");
    screen.update(ui::atlas::AtlasAction::Quit);
    assert!(screen.quit());
}

/// The states table of 20 lotz-20 EA LL runs: most implicated first, scrollable, the
/// selected state's strongest run below; and under CLL with its three long-term-memory columns.
#[test]
fn the_atlas_screen_of_lotz_20_ea_ll_and_cll() {
    use ui::atlas::AtlasAction;
    for memory in ["ll", "cll"] {
        let (heading, atlas) = lotz20_atlas(memory, "table");
        assert!(atlas.states.len() > 1, "{memory}: {} states", atlas.states.len());
        let mut screen = ui::atlas::AtlasScreen::new(heading).with_color(false);
        screen.update(AtlasAction::Built(Box::new(atlas.clone())));
        settings().bind(|| snap_atlas(&format!("lotz-20_ea_{memory}"), &screen));
        if memory == "ll" {
            // `?`: the screen's keys and what its columns mean, over the table.
            let mut help = screen.clone();
            help.update(AtlasAction::Help);
            settings().bind(|| snap_atlas("help", &help));
            let frame = text(&atlas_screen(&help, 80, 24));
            assert!(frame.contains("Atlas help") && frame.contains("Backspace back to the atlas"), "{frame}");
        }
        let frame = text(&atlas_screen(&screen, 160, 48));
        assert!(frame.contains("Forgetting atlas · lotz-20 · ea"), "{frame}");
        assert_eq!(frame.contains("in LTM"), memory == "cll", "{frame}");
        let top = &atlas.states[0];
        assert!(frame.contains(&format!("{}/20", top.runs)), "{frame}");
        // The selection moves and the panel follows it; End and Home reach both ends.
        screen.update(AtlasAction::Resize(80, 24));
        screen.update(AtlasAction::End);
        assert_eq!(screen.selected(), atlas.states.len() - 1);
        let last = &atlas.states[atlas.states.len() - 1];
        let frame = text(&atlas_screen(&screen, 80, 24));
        assert!(frame.contains(&format!("state {} {}", last.state, last.state_label)), "{frame}");
        screen.update(AtlasAction::Home);
        screen.update(AtlasAction::Down);
        assert_eq!(screen.selected_state(), atlas.states.get(1));
        screen.update(AtlasAction::PageDown);
        assert_eq!(screen.selected(), (1 + screen.page()).min(atlas.states.len() - 1));
        assert!(screen.top() <= screen.selected() && screen.selected() < screen.top() + screen.page());
        screen.update(AtlasAction::PageUp);
        assert_eq!(screen.selected(), 1);
    }
}

// ---------------------------------------------------------------------------------------------
// The help's legend against what the panels draw

/// Characters that draw rather than mark: letters and digits, blank space, borders, and the
/// plain punctuation of words and numbers.
fn draws(c: char) -> bool {
    c.is_ascii_alphanumeric()
        || c.is_whitespace()
        || ('\u{2500}'..='\u{257F}').contains(&c)
        || ".,:;()'\"-/`=_[]".contains(c)
}

/// A mark as the legend writes it: braille dots are the curves (⡇), whichever dots they are
/// (⣿, the third subtask's mark, has its own); every number is `9`.
fn shape_of(mark: &str) -> String {
    let mut out = String::new();
    for c in mark.chars() {
        let c = if ('\u{2800}'..='\u{28FF}').contains(&c) && c != '⣿' { '⡇' } else { c };
        if c.is_ascii_digit() || (c == '.' && out.ends_with('9')) {
            if !out.ends_with('9') {
                out.push('9');
            }
        } else {
            out.push(c);
        }
    }
    out.replace("9.9", "9").replace("9.", "9")
}

/// The marks a frame shows, each with a sample of where: every character that is no letter,
/// digit, border or plain punctuation; every lone letter (an origin, an agent, `t`); every word
/// with a number and a mark in it (`+6`, `buf≥5`, `1:1×5`, `0.81~`, `nop@L1`) or a unit after
/// a slash (`1 step/f`). Agents' letters are one mark, `A` (the World writes a grounded one
/// small); cut words (`l…#49`) are no letters.
fn marks_in(frame: &str, agents: &str) -> Vec<(String, String)> {
    let mut found = Vec::new();
    for line in frame.lines() {
        for c in line.chars().filter(|c| !draws(*c)) {
            found.push((shape_of(&c.to_string()), line.to_string()));
        }
        let words: Vec<&str> = line
            .split(|c: char| c.is_whitespace() || ('\u{2500}'..='\u{257F}').contains(&c))
            .map(|w| {
                w.trim_start_matches(['▶', 'Δ', '↺', '*', '≠', '▸', '!', '»', '('])
                    .trim_end_matches([',', ')', ':', ';'])
            })
            .collect();
        let mut mark = |m: String| found.push((m, line.to_string()));
        for bracket in brackets_in(line) {
            mark(bracket);
        }
        for (i, word) in words.iter().enumerate() {
            let digits = word.chars().any(|c| c.is_ascii_digit());
            if word.len() == 1 && word.chars().all(|c| c.is_ascii_alphabetic()) {
                mark(if agents.contains(&word.to_uppercase()) { "A".to_string() } else { word.to_string() });
            } else if let Some((_, layer)) = word.split_once('@') {
                mark(format!("9@{}", shape_of(layer)));
            } else if let Some((_, more)) = word.split_once('+').filter(|(a, m)| {
                a.chars().all(|c| c.is_ascii_alphabetic()) && !m.is_empty() && m.chars().all(|c| c.is_ascii_digit())
            }) {
                mark(format!("+{}", shape_of(more)));
            } else if digits && word.chars().any(|c| "+≥×~%>:".contains(c)) {
                mark(shape_of(word));
            } else if let Some((_, unit)) =
                word.split_once('/').filter(|(_, u)| !u.is_empty() && u.chars().all(|c| c.is_ascii_alphabetic()))
            {
                let number = i
                    .checked_sub(1)
                    .and_then(|j| words.get(j))
                    .is_some_and(|w| !w.is_empty() && w.chars().all(|c| c.is_ascii_digit()));
                let _ = unit;
                mark(format!("{}{}", if number { "9 " } else { "" }, shape_of(word)));
            }
        }
    }
    found
}

/// The legend's entry for a mark: the one whose mark it is, or (for a character) the one
/// whose mark has it, or (for a word) the one whose mark has the word in it.
/// The LO*TZ brackets of a line, as the legend writes them (`└──┘`, `╘══╛`, or a single bit's
/// `┴`, `╧`): a panel's row (between two `│`) indented and holding bracket glyphs only. Other
/// box-drawing characters are the panels' borders.
fn brackets_in(line: &str) -> Vec<String> {
    let inner: Vec<&str> = line.split('│').collect();
    let rows = inner.get(1..inner.len().saturating_sub(1)).unwrap_or_default();
    let glyphs = "└─┘╘═╛┴╧";
    let mut found = Vec::new();
    for row in rows.iter().filter(|r| r.starts_with(' ') && r.trim().chars().all(|c| glyphs.contains(c) || c == ' ')) {
        let mut chars = row.trim().chars().filter(|c| *c != ' ').peekable();
        while let Some(c) = chars.next() {
            let bracket = match c {
                '└' | '╘' => {
                    let end = if c == '└' { '┘' } else { '╛' };
                    while chars.next_if(|n| *n != end).is_some() {}
                    chars.next();
                    if c == '└' { "└──┘" } else { "╘══╛" }
                }
                '┴' => "┴",
                '╧' => "╧",
                _ => "?bracket",
            };
            found.push(bracket.to_string());
        }
    }
    found
}

fn entries_for(mark: &str) -> Vec<&'static str> {
    use cll_lab::ui::view::help::LEGEND;
    let all: Vec<&'static str> = LEGEND.iter().flat_map(|(_, marks)| marks.iter().map(|m| m.mark)).collect();
    let exact: Vec<&'static str> = all.iter().copied().filter(|m| shape_of(m) == mark).collect();
    if !exact.is_empty() || mark.chars().count() > 1 {
        return exact;
    }
    all.into_iter().filter(|m| shape_of(m).contains(mark)).collect()
}

/// Every mark the screen shows, in the states that show them all (both scenarios, both
/// learners, both memories side by side, mid-episode, an inspected event's rows, the events
/// list, a lesson's spotlit panel and rows, at 80×24 and 160×48), has one meaning in the help's
/// legend: the marks are read off the rendered frames, not listed by hand.
#[test]
fn every_mark_the_screen_shows_has_one_meaning_in_the_help() {
    let mut frames: Vec<(String, String)> = Vec::new();
    let keep = |name: &str, app: &App, frames: &mut Vec<(String, String)>| {
        // The status bar's key hints are keys, not marks: the handout's frames drop them too.
        for (w, h) in SIZES {
            let mut screen_rows = rows(screen(app, w, h).backend().buffer());
            if let Some(status) = screen_rows.last_mut() {
                *status = status.split(" │ ? help").next().unwrap_or_default().to_string();
            }
            frames.push((format!("{name} {w}x{h}"), screen_rows.join("\n")));
        }
    };
    let mut uav = app("uav-quick", &overrides(None, Some(6)), None);
    apply(&mut uav, &[Action::FinishLayer]);
    keep("uav ea after layer 1", &uav, &mut frames);
    apply(&mut uav, &[Action::FinishEpisode, Action::Step, Action::Step, Action::Step]);
    keep("uav ea mid-episode", &uav, &mut frames);
    apply(&mut uav, &[Action::FinishLayer, Action::Faster, Action::Faster, Action::Faster]);
    keep("uav ea after layer 2, faster", &uav, &mut frames);
    for _ in 0..10 {
        uav.update(Action::Faster);
    }
    keep("uav ea full speed", &uav, &mut frames);
    let mut q = app("uav-quick", &overrides(Some(LearnerKind::Q), Some(6)), None);
    apply(&mut q, &[Action::FinishLayer, Action::FinishEpisode, Action::Step]);
    keep("uav q mid-layer 2", &q, &mut frames);
    // Side by side, LL and CLL differ on some pairs (≠) in the final layer.
    let mut both = app("uav-quick", &overrides(None, Some(20)), Some(MemoryChoice::Both));
    apply(&mut both, &[Action::FinishLayer, Action::FinishLayer]);
    keep("uav both", &both, &mut frames);
    apply(&mut both, &repeat(Action::FinishEpisode, 10));
    apply(&mut both, &repeat(Action::Step, 40));
    keep("uav both in the final layer", &both, &mut frames);
    let mut lotz = app("lotz-8", &overrides(None, None), Some(MemoryChoice::Both));
    apply(&mut lotz, &[Action::FinishLayer, Action::FinishLayer, Action::FinishLayer]);
    keep("lotz both", &lotz, &mut frames);
    let mut lotz = app("lotz-8", &overrides(None, None), None);
    apply(&mut lotz, &[Action::FinishLayer, Action::FinishEpisode, Action::Step, Action::Step]);
    keep("lotz cll mid-episode", &lotz, &mut frames);
    // A single bit counted draws its own bracket: stepped until LO and TZ have each shown one.
    let mut single = app("lotz-8", &overrides(None, None), None);
    let mut shown_single = (false, false);
    for _ in 0..3000 {
        let world = rows(panel(&single, Panel::World, 0, 40, 10).backend().buffer()).join("\n");
        let (lo, tz) = (world.contains('┴'), world.contains('╧'));
        if (lo && !shown_single.0) || (tz && !shown_single.1) {
            frames.push(("lotz a single bit counted".to_string(), world));
            shown_single = (shown_single.0 || lo, shown_single.1 || tz);
        }
        if shown_single == (true, true) || single.all_finished() {
            break;
        }
        single.update(Action::FinishEpisode);
    }
    // An inspected event names its pairs in the memory panels (drawn without the overlay).
    let mut ll = app("lotz-8", &overrides(None, None), Some(MemoryChoice::Ll));
    apply(&mut ll, &[Action::FinishLayer, Action::FinishLayer, Action::FinishLayer, Action::Inspect]);
    for which in [Panel::WorkingMemory, Panel::LayerEnds] {
        let drawn = rows(panel(&ll, which, 0, 60, 16).backend().buffer()).join("\n");
        frames.push((format!("lotz ll inspected {which:?}"), drawn));
    }
    // A lesson spotlights a panel and rows (its narration is prose, not marks: left out).
    let lesson = cll_lab::lesson::load("lotz-reintroduction").unwrap();
    let mut taught = App::following_lesson(lesson, Budget::Unlimited { episodes_per_tick: 1 }).unwrap();
    let mut step = 0;
    while !taught.lesson_done() {
        let frame = cll_lab::replay::frames::plain(&cll_lab::ui::frame(&taught, (100, 32)));
        let mut narration = false;
        let panels: Vec<&str> = frame
            .lines()
            .take(31)
            .filter(|l| {
                let inside = narration || l.contains("┌ Narration");
                narration = inside && !l.starts_with('└');
                !inside
            })
            .collect();
        frames.push((format!("lesson lotz-reintroduction at {step}"), panels.join("\n")));
        taught.update(Action::NextStep);
        step += 1;
    }

    let mut missing = Vec::new();
    let mut shown = std::collections::BTreeSet::new();
    for (name, frame) in &frames {
        for (mark, line) in marks_in(frame, "ABCD") {
            let entries = entries_for(&mark);
            if entries.len() != 1 {
                missing.push(format!("{mark:?} has {} meanings {entries:?} ({name}: {line:?})", entries.len()));
            }
            shown.insert(mark);
        }
    }
    missing.sort();
    missing.dedup_by(|a, b| a.split(" (").next() == b.split(" (").next());
    assert!(missing.is_empty(), "marks the help does not explain once:\n{}", missing.join("\n"));
    // The frames showed the marks the issue names, so the test checks something.
    for mark in [
        "Δ",
        "↺",
        "~",
        "▶",
        "*",
        "r",
        "m",
        "L",
        "A",
        "9 step/f",
        "+9",
        "9:9×9",
        "buf≥9",
        "9@L9",
        "•",
        "▀",
        "◆",
        "»",
        "!",
        "≠",
        "└──┘",
        "╘══╛",
        "┴",
        "╧",
    ] {
        assert!(shown.contains(mark), "no frame showed {mark}: {shown:?}");
    }
    // And every entry is on the help as it is drawn, on a screen tall enough for all of it.
    let mut tall = uav.clone();
    apply(&mut tall, &[Action::Resize(120, 80), Action::Help]);
    let help = rows(screen(&tall, 120, 80).backend().buffer()).join("\n");
    for (_, marks) in cll_lab::ui::view::help::LEGEND {
        for m in *marks {
            assert!(help.contains(&format!("{} {}", m.mark, m.meaning)), "{} {} not on the help", m.mark, m.meaning);
        }
    }
}

/// However short the Agents panel, it shows an agent: with room for two lines, one agent's row
/// and how many more there are, not the columns' names and a line saying that every row is cut;
/// with more room, the header is back over the rows.
#[test]
fn a_short_agents_panel_shows_an_agent_and_how_many_more() {
    let mut app = app("uav-quick", &overrides(None, Some(6)), None);
    apply(&mut app, &[Action::FinishEpisode, Action::Step]);
    let short = rows(panel(&app, Panel::Agents, 0, 60, 4).backend().buffer());
    assert!(short[1].starts_with("│▶A "), "{short:#?}");
    assert!(short[2].starts_with("│↓ 3 more"), "{short:#?}");
    let taller = rows(panel(&app, Panel::Agents, 0, 60, 5).backend().buffer());
    assert!(taller[1].contains("state before"), "{taller:#?}");
    assert!(taller[2].starts_with("│▶A ") && taller[3].starts_with("│↓ 3 more"), "{taller:#?}");
}

/// A panel's title too long for its border is cut with `…`, its note before its name.
#[test]
fn a_cut_title_ends_in_an_ellipsis() {
    let app = app("uav-quick", &overrides(None, Some(6)), None);
    let narrow = rows(panel(&app, Panel::LongTermMemory, 0, 14, 4).backend().buffer());
    assert_eq!(narrow[0], "┌ Long-term…─┐", "{narrow:#?}");
    let scores = rows(panel(&app, Panel::Scores, 0, 16, 6).backend().buffer());
    assert_eq!(scores[0], "┌ Scores L1 Re…┐", "{scores:#?}");
    let wide = rows(panel(&app, Panel::LongTermMemory, 0, 40, 4).backend().buffer());
    assert!(wide[0].starts_with("┌ Long-term memory A · 0 ─") && !wide[0].contains('…'), "{wide:#?}");
}
