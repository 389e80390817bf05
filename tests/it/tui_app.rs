//! The lab's state machine: every action's effect on `App`, stepping back and forth to identical
//! moments.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use cll_lab::engine::Moment;
use cll_lab::experiment::record::Pick;
use cll_lab::scenario::{LearnerKind, Overrides, Profile};
use cll_lab::ui::layout::PANELS;
use cll_lab::ui::view::content_lines;
use cll_lab::ui::{self, Action, App, Budget, MemoryChoice, Panel, ViewModel};

fn overrides(learner: Option<LearnerKind>, episodes: Option<u64>) -> Overrides {
    Overrides { seed: Some(1), learner, memory: None, episodes, profile: None, set: Vec::new(), limits: None }
}

fn app_with(scenario: &str, overrides: &Overrides, memory: Option<MemoryChoice>) -> App {
    let labs = ui::open_labs(&cll_lab::scenario::Registry::builtin(), scenario, overrides, memory).unwrap();
    App::new(labs, Budget::Unlimited { episodes_per_tick: 10 }).with_color(false)
}

/// uav-quick, EA with CLL, 6 episodes a layer (18 in all).
fn uav() -> App {
    app_with("uav-quick", &overrides(None, Some(6)), None)
}

/// uav-quick, Q-learning with the 2014 simulator's semantics, 6 episodes a layer.
fn uav_q_compat() -> App {
    app_with(
        "uav-quick",
        &Overrides { profile: Some(Profile::Compat2014), ..overrides(Some(LearnerKind::Q), Some(6)) },
        None,
    )
}

fn apply(app: &mut App, actions: &[Action]) {
    for &action in actions {
        app.update(action);
    }
}

fn times(app: &mut App, action: Action, n: usize) {
    for _ in 0..n {
        app.update(action);
    }
}

fn moment(app: &App) -> Moment {
    app.lead().moment()
}

fn at(episode: u64, time_step: usize) -> Moment {
    Moment { episode, time_step }
}

/// Asserts that `app` is at the very same moment as `recorded`: the same view model and the same
/// engine snapshot of every run.
#[track_caller]
fn assert_same_moment(app: &App, recorded: &App, what: &str) {
    assert_eq!(moment(app), moment(recorded), "{what}: moment");
    assert_eq!(ViewModel::build(app), ViewModel::build(recorded), "{what}: view model");
    for (run, (now, then)) in app.sides().iter().zip(recorded.sides()).enumerate() {
        assert!(now.lab.snapshot() == then.lab.snapshot(), "{what}: engine snapshot of run {run} differs");
        assert_eq!(now.events_now(), then.events_now(), "{what}: forgetting events of run {run}");
    }
}

// ---------------------------------------------------------------------------------------------
// Moving through a run

#[test]
fn finish_episode_advances_the_episode_by_one() {
    let mut app = uav();
    assert_eq!(moment(&app), at(0, 0));
    app.update(Action::FinishEpisode);
    assert_eq!(moment(&app), at(1, 0));
    app.update(Action::FinishEpisode);
    assert_eq!(moment(&app), at(2, 0));
    // From inside an episode it finishes that episode, not the next one.
    times(&mut app, Action::Step, 5);
    assert_eq!(moment(&app), at(2, 5));
    app.update(Action::FinishEpisode);
    assert_eq!(moment(&app), at(3, 0));
    assert_eq!(app.goal(), None);
    assert_eq!(ViewModel::build(&app).status.episode, "after ep 2 of 18");
}

#[test]
fn step_advances_the_time_step() {
    let mut app = uav();
    app.update(Action::Step);
    assert_eq!(moment(&app), at(0, 1));
    app.update(Action::Step);
    assert_eq!(moment(&app), at(0, 2));
    let vm = ViewModel::build(&app);
    assert_eq!(vm.status.time_step, "2/35");
    assert_eq!(vm.status.episode, "ep 0/18");
    assert!(!vm.status.between);
    // The refuel layer's episodes last 35 steps: the 35th step ends the episode.
    times(&mut app, Action::Step, 33);
    assert_eq!(moment(&app), at(1, 0));
}

#[test]
fn finish_layer_moves_to_the_next_layer() {
    let mut app = uav();
    assert_eq!(app.lead().position().layer, 0);
    app.update(Action::FinishLayer);
    assert_eq!(app.lead().position().layer, 1);
    assert_eq!(moment(&app), at(6, 0));
    assert_eq!(app.lead().layer_ends().len(), 1);
    assert_eq!(ViewModel::build(&app).status.layer, "2/3");
    // From the middle of a layer.
    apply(&mut app, &[Action::FinishEpisode, Action::Step]);
    app.update(Action::FinishLayer);
    assert_eq!(app.lead().position().layer, 2);
    assert_eq!(moment(&app), at(12, 0));
    app.update(Action::FinishLayer);
    assert!(app.all_finished());
    assert_eq!(moment(&app).episode, 18);
    assert_eq!(ViewModel::build(&app).status.activity, "finished");
    // Nothing more to do: finishing again changes nothing.
    let before = app.clone();
    app.update(Action::FinishLayer);
    assert_same_moment(&app, &before, "finish-layer at the end");
}

#[test]
fn finish_layer_on_lotz_stops_where_the_layer_halts() {
    let mut app = app_with("lotz-8", &overrides(None, None), None);
    app.update(Action::FinishLayer);
    let p = app.lead().position();
    assert_eq!(p.layer, 1);
    // lotz-8's first layer halts once leading ones reach 8, well before its 1000-episode budget.
    assert_eq!(p.episode, app.lead().layer_ends()[0].end_episode);
    assert!(p.episode < 1000);
}

#[test]
fn jump_to_lands_at_the_episode_forward_and_backward() {
    let mut app = uav();
    app.update(Action::Jump(10));
    assert_eq!(moment(&app), at(10, 0));
    assert_eq!(app.lead().position().layer, 1);
    app.update(Action::Jump(3));
    assert_eq!(moment(&app), at(3, 0));
    assert_eq!(app.lead().position().layer, 0);
    // From the middle of an episode, back to its start.
    times(&mut app, Action::Step, 4);
    app.update(Action::Jump(3));
    assert_eq!(moment(&app), at(3, 0));
    app.update(Action::Jump(14));
    assert_eq!(moment(&app), at(14, 0));
    app.update(Action::Jump(0));
    assert_eq!(moment(&app), at(0, 0));
    // Beyond the run: a message, and the lab stays where it was.
    app.update(Action::Jump(1_000));
    assert_eq!(moment(&app), at(0, 0));
    assert_eq!(app.notice(), Some("episode 1000 is past the run's budget (18 episodes)"));
    app.update(Action::Jump(18));
    assert!(app.all_finished());
    assert_eq!(app.goal(), None);
}

#[test]
fn a_jump_back_gives_the_same_moment_as_getting_there_directly() {
    let mut direct = uav();
    direct.update(Action::Jump(7));
    let mut detour = uav();
    apply(&mut detour, &[Action::Jump(15), Action::Step, Action::Jump(7)]);
    assert_same_moment(&detour, &direct, "jump 15 then back to 7");
}

/// Back by steps and episodes, then forward to the recorded moment: everything is as it was.
fn back_and_forth_returns_to_identical_moments(mut app: App) {
    apply(&mut app, &[Action::FinishEpisode, Action::FinishEpisode]);
    times(&mut app, Action::Step, 5);
    assert_eq!(moment(&app), at(2, 5));
    let recorded = app.clone();

    // Back 3 steps, forward 3.
    times(&mut app, Action::BackStep, 3);
    assert_eq!(moment(&app), at(2, 2));
    times(&mut app, Action::Step, 3);
    assert_same_moment(&app, &recorded, "3 steps back, 3 forward");

    // Back to the episode's start, forward 5 steps.
    app.update(Action::BackEpisode);
    assert_eq!(moment(&app), at(2, 0));
    times(&mut app, Action::Step, 5);
    assert_same_moment(&app, &recorded, "back-episode, 5 steps forward");

    // Back over an episode boundary: the last step of the episode before.
    app.update(Action::FinishEpisode);
    let end = app.clone();
    assert_eq!(moment(&end), at(3, 0));
    app.update(Action::BackStep);
    assert_eq!(moment(&app), at(2, 34));
    app.update(Action::Step);
    assert_same_moment(&app, &end, "back one step over an episode's end, one forward");

    // Back two episodes, forward with finish-episode.
    apply(&mut app, &[Action::BackEpisode, Action::BackEpisode]);
    assert_eq!(moment(&app), at(1, 0));
    apply(&mut app, &[Action::FinishEpisode, Action::FinishEpisode]);
    assert_same_moment(&app, &end, "two episodes back, two forward");

    // Over a layer's end: the layer's first step back lands in the layer before.
    app.update(Action::FinishLayer);
    let layer_start = app.clone();
    assert_eq!(moment(&layer_start), at(6, 0));
    assert_eq!(app.lead().position().layer, 1);
    app.update(Action::BackStep);
    assert_eq!(moment(&app), at(5, 34));
    assert_eq!(app.lead().position().layer, 0);
    app.update(Action::Step);
    assert_same_moment(&app, &layer_start, "back over the layer end, one step forward");
    app.update(Action::BackEpisode);
    assert_eq!(moment(&app), at(5, 0));
    app.update(Action::FinishEpisode);
    assert_same_moment(&app, &layer_start, "back an episode over the layer end, finish it again");

    // Deep into layer 2, back by steps, forward by steps.
    times(&mut app, Action::Step, 60);
    let deep = app.clone();
    times(&mut app, Action::BackStep, 25);
    assert_eq!(moment(&app), at(6, 35));
    times(&mut app, Action::Step, 25);
    assert_same_moment(&app, &deep, "25 steps back and forth in layer 2");
}

#[test]
fn back_and_forth_is_identical_for_uav_ea_cll() {
    back_and_forth_returns_to_identical_moments(uav());
}

#[test]
fn back_and_forth_is_identical_for_uav_q_compat_2014() {
    back_and_forth_returns_to_identical_moments(uav_q_compat());
}

#[test]
fn back_and_forth_is_identical_for_memory_both() {
    back_and_forth_returns_to_identical_moments(app_with(
        "uav-quick",
        &overrides(None, Some(6)),
        Some(MemoryChoice::Both),
    ));
}

#[test]
fn back_step_at_the_start_of_the_run_stays_there() {
    let mut app = uav();
    let start = app.clone();
    apply(&mut app, &[Action::BackStep, Action::BackEpisode]);
    assert_same_moment(&app, &start, "back at the start");
}

#[test]
fn back_and_forth_on_lotz_is_identical() {
    let mut app = app_with("lotz-8", &overrides(None, None), Some(MemoryChoice::Cll));
    apply(&mut app, &[Action::FinishLayer, Action::Jump(70)]);
    times(&mut app, Action::Step, 3);
    let recorded = app.clone();
    times(&mut app, Action::BackStep, 11);
    assert_eq!(moment(&app), at(69, 0));
    times(&mut app, Action::Step, 11);
    assert_same_moment(&app, &recorded, "lotz 11 steps back and forth");
    apply(&mut app, &[Action::Jump(2), Action::Jump(70)]);
    times(&mut app, Action::Step, 3);
    assert_same_moment(&app, &recorded, "lotz jump back and forth");
}

// ---------------------------------------------------------------------------------------------
// The lab's own state

#[test]
fn help_toggles() {
    let mut app = uav();
    assert!(!app.help_open());
    assert_eq!(ViewModel::build(&app).help, None);
    app.update(Action::Help);
    assert!(app.help_open());
    let help = ViewModel::build(&app).help.unwrap();
    assert!(help.bindings.iter().any(|(keys, what)| keys == "L" && what == "finish the layer"), "{help:?}");
    // At 80×24 the help is longer than the screen: `?` turns a page, then closes the help.
    let extent = app.help_extent();
    assert!(extent.lines > extent.page && extent.page == 21, "{extent:?}");
    assert_eq!(app.help_top(), 0);
    app.update(Action::Help);
    assert!(app.help_open());
    assert_eq!(app.help_top(), extent.page.min(extent.last_top()));
    assert_eq!(ViewModel::build(&app).help.map(|h| h.top), Some(app.help_top()));
    // `?` on the last page closes it.
    while app.help_top() < extent.last_top() {
        app.update(Action::Help);
    }
    app.update(Action::Help);
    assert!(!app.help_open());
    assert_eq!(ViewModel::build(&app).help, None);
    // The scroll keys move a line, a page, or to either end, and keep the help open.
    app.update(Action::Help);
    app.update(Action::ScrollDown);
    assert_eq!(app.help_top(), 1);
    app.update(Action::PageDown);
    assert_eq!(app.help_top(), (1 + extent.page).min(extent.last_top()));
    app.update(Action::ScrollBottom);
    assert_eq!(app.help_top(), extent.last_top());
    app.update(Action::ScrollDown);
    assert_eq!(app.help_top(), extent.last_top(), "no further than the last page");
    app.update(Action::ScrollUp);
    assert_eq!(app.help_top(), extent.last_top() - 1);
    app.update(Action::ScrollTop);
    assert_eq!(app.help_top(), 0);
    app.update(Action::PageUp);
    assert!(app.help_open() && app.help_top() == 0);
    app.update(Action::Close);
    assert!(!app.help_open());
    // A screen with room for everything has one page: `?` shows and hides it.
    app.update(Action::Resize(160, 48));
    app.update(Action::Help);
    assert!(app.help_open());
    app.update(Action::Help);
    assert!(!app.help_open());
}

#[test]
fn next_agent_cycles_through_the_four_uavs_and_wraps() {
    let mut app = uav();
    app.update(Action::FinishEpisode);
    let names: Vec<String> = (0..5)
        .map(|_| {
            let vm = ViewModel::build(&app);
            let selected: Vec<usize> =
                vm.sides[0].agents.rows.iter().enumerate().filter(|(_, a)| a.selected).map(|(i, _)| i).collect();
            assert_eq!(selected, vec![app.agent()]);
            let name = vm.sides[0].working.agent_name.clone();
            app.update(Action::NextAgent);
            name
        })
        .collect();
    assert_eq!(app.agent(), 1);
    assert_eq!(names[0], names[4]);
    let distinct: std::collections::BTreeSet<&String> = names[..4].iter().collect();
    assert_eq!(distinct.len(), 4, "{names:?}");
    let order: Vec<usize> = {
        let mut app = uav();
        (0..9)
            .map(|_| {
                app.update(Action::NextAgent);
                app.agent()
            })
            .collect()
    };
    assert_eq!(order, vec![1, 2, 3, 0, 1, 2, 3, 0, 1]);
    let mut app = uav();
    app.update(Action::PrevAgent);
    assert_eq!(app.agent(), 3);
}

#[test]
fn lotz_has_one_agent_to_cycle() {
    let mut app = app_with("lotz-8", &overrides(None, None), None);
    apply(&mut app, &[Action::NextAgent, Action::NextAgent, Action::PrevAgent]);
    assert_eq!(app.agent(), 0);
}

#[test]
fn focus_next_cycles_the_panels_in_screen_order() {
    let mut app = uav();
    assert_eq!(app.focus(), Panel::World);
    let mut seen = Vec::new();
    for _ in 0..PANELS.len() {
        seen.push(app.focus());
        app.update(Action::FocusNext);
    }
    // Screen order: the top row left to right (World, Agents, Scores below Agents), then the
    // memories' row.
    use Panel::*;
    assert_eq!(seen, vec![World, Agents, Scores, WorkingMemory, LongTermMemory, LayerEnds]);
    assert_eq!(app.focus(), Panel::World);
    app.update(Action::FocusPrev);
    assert_eq!(app.focus(), Panel::LayerEnds, "Shift-Tab from the first goes to the last on screen");
    assert_eq!(ViewModel::build(&app).focus, Panel::LayerEnds);
}

fn focus(app: &mut App, panel: Panel) {
    while app.focus() != panel {
        app.update(Action::FocusNext);
    }
}

#[test]
fn scrolling_is_clamped_to_the_content() {
    let mut app = uav();
    apply(&mut app, &[Action::FinishLayer, Action::FinishLayer]);
    // Working memory and Layer ends move a selected row (tested below); the others scroll.
    for panel in PANELS.into_iter().filter(|p| !matches!(p, Panel::WorkingMemory | Panel::LayerEnds)) {
        focus(&mut app, panel);
        let lines = content_lines(&app, panel);
        times(&mut app, Action::ScrollDown, 500);
        assert_eq!(app.scroll_of(panel), lines.saturating_sub(1), "{panel:?} after scrolling down");
        times(&mut app, Action::PageDown, 50);
        assert_eq!(app.scroll_of(panel), lines.saturating_sub(1), "{panel:?} after paging down");
        assert_eq!(ViewModel::build(&app).scroll_of(panel), lines.saturating_sub(1));
        times(&mut app, Action::ScrollUp, 3);
        assert_eq!(app.scroll_of(panel), lines.saturating_sub(4), "{panel:?} after 3 up");
        times(&mut app, Action::PageUp, 50);
        assert_eq!(app.scroll_of(panel), 0, "{panel:?} after paging up");
        app.update(Action::ScrollBottom);
        assert_eq!(app.scroll_of(panel), lines.saturating_sub(1), "{panel:?} after End");
        app.update(Action::ScrollTop);
        assert_eq!(app.scroll_of(panel), 0, "{panel:?} after Home");
    }
    // The working memory's rows are the selected agent's pairs: j / k move the selected one, and
    // the panel scrolls to keep it on screen, down to the last and back up to the first.
    focus(&mut app, Panel::WorkingMemory);
    times(&mut app, Action::PageDown, 20);
    let vm = ViewModel::build(&app);
    let pairs = &vm.sides[0].working.pairs;
    assert!(pairs.len() > 1);
    assert_eq!(app.selected(), pairs.last().map(|p| p.state));
    assert!(pairs.last().is_some_and(|p| p.selected));
    assert!(app.scroll_of(Panel::WorkingMemory) > 0 && app.scroll_of(Panel::WorkingMemory) < pairs.len());
    times(&mut app, Action::PageUp, 20);
    assert_eq!(app.selected(), pairs.first().map(|p| p.state));
    assert_eq!(app.scroll_of(Panel::WorkingMemory), 0);
    // End and Home: the last row and the first, from no selection too.
    app.update(Action::ScrollBottom);
    assert_eq!(app.selected(), pairs.last().map(|p| p.state));
    app.update(Action::ScrollTop);
    assert_eq!(app.selected(), pairs.first().map(|p| p.state));
    let mut fresh = app_with("uav-quick", &overrides(None, Some(6)), None);
    apply(&mut fresh, &[Action::FinishLayer, Action::FinishLayer]);
    focus(&mut fresh, Panel::WorkingMemory);
    fresh.update(Action::ScrollBottom);
    assert_eq!(fresh.selected(), pairs.last().map(|p| p.state), "End with no row selected");
}

#[test]
fn a_scroll_stays_inside_content_that_shrinks() {
    let mut app = uav();
    apply(&mut app, &[Action::FinishLayer, Action::FinishLayer]);
    focus(&mut app, Panel::LayerEnds);
    times(&mut app, Action::ScrollDown, 500);
    assert!(app.scroll_of(Panel::LayerEnds) > 0);
    // Back before any layer end: nothing to scroll, once the frame is built on it.
    app.update(Action::Jump(2));
    assert_eq!(content_lines(&app, Panel::LayerEnds), 0);
    assert_eq!(ui::view_model(&mut app).scroll_of(Panel::LayerEnds), 0);
    assert_eq!(app.scroll_of(Panel::LayerEnds), 0);
}

#[test]
fn a_frame_measures_what_the_keys_after_it_scroll_by() {
    let mut app = uav();
    apply(&mut app, &[Action::FinishLayer, Action::FinishLayer]);
    focus(&mut app, Panel::LayerEnds);
    // Nothing measured on this state yet: a scroll needs the content, a tick does not.
    assert!(app.needs_content(Action::ScrollDown));
    assert!(!app.needs_content(Action::Tick));
    let frame = ui::view_model(&mut app);
    // The frame's measure serves the keys, and scrolling changes no content.
    assert!(!app.needs_content(Action::ScrollDown));
    times(&mut app, Action::ScrollDown, 500);
    assert!(!app.needs_content(Action::ScrollDown));
    let end = app.scroll_of(Panel::LayerEnds);
    assert!(end > 0 && end < frame.sides[0].layer_ends.lines(), "{end}");
    // A jump back may leave the scroll past the end: the next frame settles it, whatever
    // the action after the jump.
    app.update(Action::Jump(2));
    assert!(app.needs_content(Action::Tick));
    assert_eq!(app.scroll_of(Panel::LayerEnds), end);
    assert_eq!(ViewModel::build(&app).scroll_of(Panel::LayerEnds), 0);
    assert_eq!(ui::view_model(&mut app).scroll_of(Panel::LayerEnds), 0);
    assert!(!app.needs_content(Action::Tick));
    assert_eq!(app.scroll_of(Panel::LayerEnds), 0);
}

#[test]
fn the_jump_prompt_lands_at_the_typed_episode() {
    let mut app = uav();
    app.update(Action::OpenJump);
    assert_eq!(app.prompt(), Some(""));
    apply(&mut app, &[Action::PromptChar('1'), Action::PromptChar('x'), Action::PromptChar('2')]);
    assert_eq!(app.prompt(), Some("12"));
    assert_eq!(ViewModel::build(&app).prompt.map(|p| p.text).as_deref(), Some("12"));
    // The prompt does not move the run until it is submitted.
    assert_eq!(moment(&app), at(0, 0));
    app.update(Action::PromptSubmit);
    assert_eq!(app.prompt(), None);
    assert_eq!(moment(&app), at(12, 0));

    // Backspace and cancel.
    apply(&mut app, &[Action::OpenJump, Action::PromptChar('4'), Action::PromptChar('5'), Action::PromptBackspace]);
    assert_eq!(app.prompt(), Some("4"));
    app.update(Action::PromptCancel);
    assert_eq!(app.prompt(), None);
    assert_eq!(moment(&app), at(12, 0));
    // Submitting nothing does nothing.
    apply(&mut app, &[Action::OpenJump, Action::PromptSubmit]);
    assert_eq!(app.prompt(), None);
    assert_eq!(moment(&app), at(12, 0));
    // Typing without an open prompt does nothing.
    app.update(Action::PromptChar('3'));
    assert_eq!(app.prompt(), None);
}

#[test]
fn quit_sets_quit() {
    let mut app = uav();
    assert!(!app.quit());
    app.update(Action::Quit);
    assert!(app.quit());
}

#[test]
fn play_then_tick_advances() {
    let mut app = uav();
    app.update(Action::Play);
    assert!(app.playing());
    assert_eq!(ViewModel::build(&app).status.activity, "playing");
    app.update(Action::Tick);
    assert_eq!(moment(&app), at(0, 1), "1 step a frame");
    app.update(Action::Faster);
    app.update(Action::Tick);
    assert_eq!(moment(&app), at(0, 11), "10 steps a frame");
    app.update(Action::Faster);
    app.update(Action::Tick);
    assert_eq!(moment(&app), at(1, 0), "1 episode a frame finishes the running one");
    app.update(Action::Tick);
    assert_eq!(moment(&app), at(2, 0));
    times(&mut app, Action::Faster, 10);
    assert_eq!(ViewModel::build(&app).status.speed, "full speed");
    app.update(Action::Tick);
    assert_eq!(moment(&app), at(12, 0), "10 episodes a tick at full speed (Budget::Unlimited)");
    app.update(Action::Tick);
    assert!(app.all_finished());
    assert!(!app.playing(), "play stops at the end");
    app.update(Action::Play);
    assert!(!app.playing());
    assert!(app.notice().is_some(), "a notice says the run has ended");
    // Pausing.
    let mut app = uav();
    apply(&mut app, &[Action::Play, Action::Play, Action::Tick]);
    assert!(!app.playing());
    assert_eq!(moment(&app), at(0, 0));
    // A manual step stops play.
    apply(&mut app, &[Action::Play, Action::Step]);
    assert!(!app.playing());
}

#[test]
fn a_tick_while_paused_does_nothing() {
    let mut app = uav();
    app.update(Action::FinishEpisode);
    let before = app.clone();
    times(&mut app, Action::Tick, 3);
    assert_same_moment(&app, &before, "ticks while paused");
}

#[test]
fn with_memory_both_the_runs_move_together() {
    let mut app = app_with("uav-quick", &overrides(None, Some(6)), Some(MemoryChoice::Both));
    assert_eq!(app.sides().len(), 2);
    assert_eq!(ViewModel::build(&app).status.memory, "ll | cll");
    let together = |app: &App, what: &str| {
        let (a, b) = (&app.sides()[0].lab, &app.sides()[1].lab);
        assert_eq!(a.moment(), b.moment(), "{what}");
        assert_eq!(a.position(), b.position(), "{what}");
    };
    let actions = [
        Action::Step,
        Action::FinishEpisode,
        Action::Step,
        Action::Step,
        Action::BackStep,
        Action::FinishLayer,
        Action::Jump(9),
        Action::BackEpisode,
        Action::Jump(2),
        Action::BackStep,
        Action::Play,
        Action::Tick,
        Action::Faster,
        Action::Faster,
        Action::Tick,
        Action::Jump(18),
    ];
    for action in actions {
        app.update(action);
        together(&app, &format!("after {action:?}"));
    }
    assert!(app.all_finished());
    let vm = ViewModel::build(&app);
    assert_eq!(vm.sides.len(), 2);
    assert_eq!(vm.sides[0].memory, cll_lab::scenario::MemoryKind::Ll);
    assert_eq!(vm.sides[1].memory, cll_lab::scenario::MemoryKind::Cll);
}

#[test]
fn with_memory_both_on_lotz_the_runs_stay_at_the_same_episode() {
    // The two runs may halt their layers at different episodes; they still share the episode.
    let mut app = app_with("lotz-8", &overrides(None, None), Some(MemoryChoice::Both));
    for action in [Action::FinishLayer, Action::FinishEpisode, Action::Step, Action::FinishLayer, Action::Jump(30)] {
        app.update(action);
        assert_eq!(app.sides()[0].lab.moment(), app.sides()[1].lab.moment(), "after {action:?}");
    }
}

#[test]
fn the_same_actions_on_two_fresh_apps_give_equal_view_models() {
    let script = [
        Action::Step,
        Action::Step,
        Action::FinishEpisode,
        Action::NextAgent,
        Action::FocusNext,
        Action::ScrollDown,
        Action::FinishLayer,
        Action::BackStep,
        Action::Jump(9),
        Action::Help,
        Action::Play,
        Action::Tick,
        Action::Faster,
        Action::Tick,
        Action::BackEpisode,
        Action::OpenJump,
        Action::PromptChar('4'),
    ];
    for make in [uav as fn() -> App, uav_q_compat] {
        let (mut a, mut b) = (make(), make());
        for action in script {
            a.update(action);
            b.update(action);
            assert_eq!(ViewModel::build(&a), ViewModel::build(&b), "after {action:?}");
        }
        assert!(a.lead().snapshot() == b.lead().snapshot());
    }
}

#[test]
fn back_and_forth_over_a_long_survey_episode() {
    let mut app = uav();
    apply(&mut app, &[Action::FinishLayer, Action::FinishLayer, Action::FinishEpisode]);
    assert_eq!(moment(&app), at(13, 0));
    let end = app.clone();
    app.update(Action::BackStep);
    assert_eq!(moment(&app), at(12, 1999));
    app.update(Action::Step);
    assert_same_moment(&app, &end, "one step back over a 2000-step episode's end and forward");
}

#[test]
fn next_and_previous_event_visit_the_forgetting_events_in_order() {
    let mut app = app_with("lotz-8", &overrides(None, None), None);
    let mut forward = Vec::new();
    while !app.all_finished() {
        app.update(Action::NextEvent);
        assert_eq!(moment(&app).time_step, 0);
        forward.push(moment(&app).episode);
    }
    app.update(Action::NextEvent);
    assert_eq!(app.notice(), Some("no later forgetting event"));
    // Every stop but the run's end is just after an event's episode.
    let ends: Vec<u64> = app.all_events().iter().map(|(_, e)| e.drop.episode as u64 + 1).collect();
    let total = moment(&app).episode;
    assert!(forward.windows(2).all(|w| w[0] < w[1]), "{forward:?}");
    assert!(forward.iter().all(|e| ends.contains(e) || *e == total), "{forward:?} vs {ends:?}");
    let mut distinct = ends.clone();
    distinct.dedup();
    assert!(distinct.len() >= 2, "{ends:?}");
    // Back through them, latest first; each stop says which event it is.
    let mut backward = Vec::new();
    loop {
        app.update(Action::PrevEvent);
        if app.notice() == Some("no earlier forgetting event") {
            break;
        }
        assert!(app.notice().is_some_and(|n| n.contains(" → ") && n.contains("at ep")), "{:?}", app.notice());
        backward.push(moment(&app).episode);
    }
    assert_eq!(app.notice(), Some("no earlier forgetting event"));
    distinct.reverse();
    assert_eq!(backward, distinct);
}

/// `--memory both`: the lead run is LL, which keeps no long-term memory; the CLL run's
/// long-term memory has many lines, and the user should be able to scroll them.
#[test]
fn in_compare_mode_the_cll_long_term_memory_scrolls() {
    let mut app = app_with("uav-quick", &overrides(None, Some(6)), Some(MemoryChoice::Both));
    apply(&mut app, &[Action::FinishLayer, Action::FinishLayer]);
    assert!(ViewModel::build(&app).sides[1].long_term.rows.len() > 10);
    focus(&mut app, Panel::LongTermMemory);
    times(&mut app, Action::ScrollDown, 5);
    assert_eq!(app.scroll_of(Panel::LongTermMemory), 5);
}

// ---------------------------------------------------------------------------------------------
// Explaining forgetting

fn lotz_ll() -> App {
    app_with("lotz-8", &Overrides { memory: Some(cll_lab::scenario::MemoryKind::Ll), ..overrides(None, None) }, None)
}

/// In the terminal (a clock budget) Enter in the inspector shows the pair history's progress at
/// once and replays the run a slice per tick; keys are answered meanwhile, and the history opens
/// once the replay is done.
#[test]
fn a_pair_history_shows_its_progress_and_is_replayed_in_slices() {
    use cll_lab::ui::app::Overlay;
    // A slice of no time: one episode a tick, whatever the machine's speed.
    let mut app = lotz_ll().with_budget(Budget::Clock(std::time::Duration::ZERO));
    app.update(Action::NextEvent);
    while app.goal().is_some() {
        app.update(Action::Tick);
    }
    app.update(Action::Inspect);
    assert!(matches!(app.overlays().last(), Some(Overlay::Inspect { .. })));
    app.update(Action::Select);
    let told = |app: &App| app.history_progress().unwrap_or_default();
    assert!(told(&app).starts_with("pair history of #"), "{:?}", told(&app));
    assert!(app.notice().is_some_and(|n| n.contains(" of ") && n.contains("Esc cancels")), "{:?}", app.notice());
    assert!(matches!(app.overlays().last(), Some(Overlay::Inspect { .. })));
    assert_eq!(app.wait(std::time::Instant::now()), Some(std::time::Duration::ZERO), "a tick is due at once");
    // A key meanwhile is answered, and the progress stays told.
    let speed = app.speed();
    app.update(Action::Faster);
    assert_ne!(app.speed(), speed);
    assert!(app.history_progress().is_some(), "the history goes on");
    let mut ticks = 0;
    let mut seen = Vec::new();
    while app.history_progress().is_some() {
        seen.push(told(&app));
        app.update(Action::Tick);
        ticks += 1;
        assert!(ticks < 100_000, "the history never ended");
    }
    assert!(ticks > 1, "the replay took one tick: no slices to tell");
    seen.dedup();
    assert!(seen.len() > 1, "the progress never moved: {seen:?}");
    assert!(matches!(app.overlays().last(), Some(Overlay::History { .. })), "{:?}", app.overlays());
    assert_eq!(app.wait(std::time::Instant::now()), None, "then idle");
}

/// `Esc` while a pair's history is replayed cancels it, and only it: the inspector stays.
#[test]
fn esc_cancels_a_pair_history_being_replayed() {
    use cll_lab::ui::app::Overlay;
    let mut app = lotz_ll().with_budget(Budget::Clock(std::time::Duration::ZERO));
    app.update(Action::NextEvent);
    while app.goal().is_some() {
        app.update(Action::Tick);
    }
    app.update(Action::Inspect);
    app.update(Action::Select);
    app.update(Action::Tick);
    assert!(app.history_progress().is_some());
    app.update(Action::Close);
    assert_eq!(app.history_progress(), None);
    assert_eq!(app.notice(), Some("pair history cancelled"));
    assert!(matches!(app.overlays().last(), Some(Overlay::Inspect { .. })), "{:?}", app.overlays());
    app.update(Action::Tick);
    assert!(matches!(app.overlays().last(), Some(Overlay::Inspect { .. })), "nothing opens after a cancel");
    assert_eq!(app.wait(std::time::Instant::now()), None);
}

#[test]
fn esc_closes_the_topmost_overlay_or_prompt_and_never_quits() {
    use cll_lab::ui::keymap::{Mode, action_for};
    use crossterm::event::{KeyCode, KeyEvent, KeyModifiers};
    let esc = KeyEvent::new(KeyCode::Esc, KeyModifiers::NONE);
    assert_eq!(action_for(esc, Mode::Lab), Some(Action::Close));
    assert_eq!(action_for(esc, Mode::List), Some(Action::Close));
    assert_eq!(action_for(esc, Mode::Digits), Some(Action::PromptCancel));
    let mut app = lotz_ll();
    app.update(Action::Close);
    assert!(!app.quit());
    app.update(Action::Help);
    app.update(Action::Close);
    assert!(!app.help_open());
    app.update(Action::OpenJump);
    app.update(Action::Close);
    assert_eq!(app.prompt(), None);
    // The event list, an event's inspector over it, a pair's history over that.
    app.update(Action::NextEvent);
    app.update(Action::Events);
    app.update(Action::Select);
    app.update(Action::Select);
    assert_eq!(app.overlays().len(), 3);
    assert!(!app.named().is_empty());
    for open in [2, 1, 0] {
        app.update(Action::Close);
        assert_eq!(app.overlays().len(), open);
    }
    assert!(!app.named().is_empty(), "the panels keep the inspected event's rows marked");
    app.update(Action::Close);
    assert!(!app.quit());
}

#[test]
fn events_are_filtered_by_subtask_and_layer_and_visited_in_order() {
    let mut app = lotz_ll();
    app.update(Action::Jump(app.lead().setup().total_episodes()));
    let all = app.listed_events();
    assert!(all.len() >= 2, "{all:?}");
    app.update(Action::EventSubtask);
    assert!(app.listed_events().iter().all(|(_, e)| e.subtask == 0));
    assert!(app.notice().is_some_and(|n| n.starts_with("events of lo, every layer")), "{:?}", app.notice());
    app.update(Action::EventSubtask);
    app.update(Action::EventSubtask);
    app.update(Action::EventSubtask);
    assert_eq!(app.listed_events(), all, "back to every subtask");
    // Layer 1 is skipped: nothing trained before it can be forgotten there.
    app.update(Action::EventLayer);
    assert!(app.listed_events().iter().all(|(_, e)| e.layer == 1));
    // n visits only what is listed, and says which event it is.
    app.update(Action::Jump(0));
    app.update(Action::NextEvent);
    let (_, first) = app.listed_events()[0];
    assert_eq!(moment(&app), at(first.drop.episode as u64 + 1, 0));
    // The event by its onset and its lowest point, and the row that found it (the rule's lag).
    let told = format!("{} · found at ep {}, 4 after its onset", app.describe_event(0, &first), first.drop.episode + 4);
    assert_eq!(app.notice(), Some(told.as_str()));
    assert_eq!(first.found, first.drop.episode + 4);
    // One numbering: the status line stands after the very episode the event names.
    let total = app.lead().setup().total_episodes();
    let status = ViewModel::build(&app).status;
    assert_eq!(status.episode, format!("after ep {} of {total}", first.drop.episode));
    assert!(status.between);
    assert!(
        app.notice().is_some_and(
            |n| n.contains(&format!(", from ep {}, lowest ep {} (L2)", first.drop.episode, first.lowest.episode))
        ),
        "{:?}",
        app.notice()
    );
    // Inside the next episode the status names that episode, with its time step.
    app.update(Action::Step);
    let status = ViewModel::build(&app).status;
    assert_eq!(status.episode, format!("ep {}/{total}", first.drop.episode + 1));
    assert!(!status.between);
}

#[test]
fn the_inspector_selects_the_agent_and_rows_it_names_and_filters_them() {
    let mut app = lotz_ll();
    app.update(Action::NextEvent);
    app.update(Action::Inspect);
    let Some(cll_lab::ui::app::Overlay::Inspect { explained, .. }) = app.overlays().last().cloned() else {
        panic!("no inspector: {:?}", app.overlays());
    };
    assert_eq!(app.selected(), Some(explained.pairs[0].state));
    app.update(Action::ScrollDown);
    assert_eq!(app.selected(), Some(explained.pairs[1].state));
    app.update(Action::Close);
    // Only the event's rows, in both memory panels.
    for _ in 0..4 {
        app.update(Action::MemoryFilter);
    }
    assert_eq!(app.row_filter(), cll_lab::ui::app::RowFilter::Named);
    let vm = ViewModel::build(&app);
    let shown: Vec<u16> = vm.sides[0].working.pairs.iter().map(|p| p.state).collect();
    let mut named: Vec<u16> = explained.pairs.iter().map(|p| p.state).collect();
    named.sort();
    assert_eq!(shown, named);
    assert!(vm.sides[0].working.pairs.iter().all(|p| p.named));
    let ends: Vec<u16> = vm.sides[0].layer_ends.rows.iter().map(|r| r.state).collect();
    assert_eq!(ends, named);
    // A search keeps the rows whose state has the words.
    app.update(Action::MemoryFilter);
    app.update(Action::Search);
    for c in "bit 7".chars() {
        app.update(Action::PromptChar(c));
    }
    app.update(Action::PromptSubmit);
    let vm = ViewModel::build(&app);
    assert_eq!(vm.sides[0].working.pairs.iter().map(|p| p.state).collect::<Vec<_>>(), vec![7]);
}

/// `cll report`'s largest-drop links open their event explained at the lowest point the line
/// reports, and the inspector there agrees pair for pair with `cll explain --at lowest`.
#[test]
fn the_reports_links_and_the_inspector_agree_with_explain_at_the_lowest_point() {
    let dir = std::env::temp_dir().join(format!("cll-report-links-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let cll = |args: &[&str]| {
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_cll")).current_dir(&dir).args(args).output().unwrap();
        assert!(out.status.success(), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
        String::from_utf8(out.stdout).unwrap()
    };
    let mut checked = (0, 0);
    for learner in ["ea", "q"] {
        let file = format!("{learner}.jsonl");
        cll(&["batch", "lotz-8", "--runs", "4", "--learner", learner, "--memory", "ll", "--out", &file]);
        let report = cll(&["report", &file]);
        for line in report.lines().filter(|l| l.contains("largest drop: ")) {
            let word = |after: &str| -> usize {
                let rest = &line[line.find(after).unwrap_or_else(|| panic!("no {after:?} in {line}")) + after.len()..];
                rest.split(|c: char| !c.is_ascii_digit()).next().unwrap().parse().unwrap()
            };
            let (run, k, lowest, onset) = (word("--run "), word("--event "), word(", lowest ep "), word(", from ep "));
            assert!(line.contains(&format!("--event {k} --at lowest`")), "{line}");
            let app = cll_lab::ui::open_from(&dir.join(&file), Pick::Run(run as u64), Some(k)).unwrap();
            let Some(cll_lab::ui::app::Overlay::Inspect { event, explained, moment, .. }) = app.overlays().last()
            else {
                panic!("no inspector: {line}")
            };
            assert_eq!(*moment, cll_lab::ui::app::EventMoment::Lowest);
            assert_eq!((event.drop.episode, event.lowest.episode), (onset, lowest), "{line}");
            assert_eq!(explained.explained, event.lowest, "{line}");
            assert_eq!(app.lead().moment(), Moment { episode: lowest as u64 + 1, time_step: 0 });
            let json = cll(&[
                "explain",
                "--from",
                &file,
                "--run",
                &run.to_string(),
                "--event",
                &k.to_string(),
                "--at",
                "lowest",
                "--format",
                "json",
            ]);
            let v: serde_json::Value = serde_json::from_str(&json).unwrap();
            let e = &v["events"][0];
            assert_eq!(e["explained_at"], "lowest");
            assert_eq!(e["lowest"]["episode"], lowest);
            assert_eq!(e["drop"]["episode"], onset);
            let pairs: Vec<(u64, u64, f64)> = e["pairs"]
                .as_array()
                .unwrap()
                .iter()
                .map(|p| {
                    (p["agent"].as_u64().unwrap(), p["state"].as_u64().unwrap(), p["restored_score"].as_f64().unwrap())
                })
                .collect();
            let shown: Vec<(u64, u64, f64)> =
                explained.pairs.iter().map(|p| (p.agent as u64, u64::from(p.state), p.restored_score)).collect();
            assert_eq!(pairs, shown, "{line}");
            assert_eq!(e["unrestored_score"].as_f64(), Some(explained.unrestored_score), "{line}");
            let restoring = explained.restoring.as_ref().map(|r| r.pairs.len());
            assert_eq!(e["restoring"]["pairs"].as_array().map(Vec::len), restoring, "{line}");
            checked.0 += 1;
            checked.1 += usize::from(lowest != onset);
        }
    }
    // Both learners' links, some of them to a lowest point after the onset.
    assert!(checked.0 >= 4 && checked.1 >= 1, "{checked:?}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Opening a batch's run at an event replays it first, in slices, telling its progress from
/// the start: never a silent wait.
#[test]
fn opening_a_batch_run_at_an_event_tells_its_replay_from_the_start() {
    let dir = std::env::temp_dir().join(format!("cll-tui-from-progress-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("b.jsonl");
    let status = std::process::Command::new(env!("CARGO_BIN_EXE_cll"))
        .args([
            "batch",
            "uav-quick",
            "--runs",
            "1",
            "--learner",
            "q",
            "--memory",
            "ll",
            "--out",
            file.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(status.status.success());
    let mut told = Vec::new();
    let app = cll_lab::ui::open_from_telling(
        &file,
        Pick::Run(0),
        Some(1),
        cll_lab::experiment::explain::At::Lowest,
        |done, total| told.push((done, total)),
    )
    .unwrap();
    let total = app.lead().setup().total_episodes();
    assert_eq!(told.first(), Some(&(0, total)), "told at once");
    // However fast the machine, and so however few the slices, the replay's end is told.
    assert_eq!(told.last(), Some(&(total, total)), "told at its end");
    assert!(told.len() >= 2 && told.windows(2).all(|w| w[0].0 <= w[1].0), "{told:?}");
    assert!(matches!(app.overlays().last(), Some(cll_lab::ui::app::Overlay::Inspect { .. })));
    // Without --event nothing is replayed, and nothing told.
    let mut quiet = 0;
    cll_lab::ui::open_from_telling(&file, Pick::Run(0), None, cll_lab::experiment::explain::At::Lowest, |_, _| {
        quiet += 1
    })
    .unwrap();
    assert_eq!(quiet, 0);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_batch_run_opens_in_the_lab_exactly_and_at_its_event() {
    let dir = std::env::temp_dir().join(format!("cll-tui-from-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("b.jsonl");
    let status = std::process::Command::new(env!("CARGO_BIN_EXE_cll"))
        .args(["batch", "lotz-8", "--runs", "3", "--memory", "ll", "--out", file.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(status.status.success());
    let app = cll_lab::ui::open_from(&file, Pick::Run(2), Some(1)).unwrap();
    assert_eq!(app.lead().setup().seed(), cll_lab::rng::run_seed(1, 2));
    let Some(cll_lab::ui::app::Overlay::Inspect { event, .. }) = app.overlays().last() else { panic!() };
    // Explained at its lowest point, the lab just after it; `--at drop` at its onset.
    assert_eq!(moment(&app), at(event.lowest.episode as u64 + 1, 0));
    let onset = event.drop.episode;
    let app = cll_lab::ui::open_from_at(&file, Pick::Run(2), Some(1), cll_lab::experiment::explain::At::Drop).unwrap();
    let Some(cll_lab::ui::app::Overlay::Inspect { explained, moment: shown, .. }) = app.overlays().last() else {
        panic!()
    };
    assert_eq!((*shown, explained.explained.episode), (cll_lab::ui::app::EventMoment::Onset, onset));
    assert_eq!(moment(&app), at(onset as u64 + 1, 0));
    for (pick, event, message) in [
        (Pick::Run(9), None, "holds no run 9 (it holds runs 0 to 2)"),
        (Pick::Line(4), None, "line 4 holds no record (records are on 1 to 3)"),
        (Pick::Run(0), Some(50), "--event takes 1 to"),
    ] {
        let e = cll_lab::ui::open_from(&file, pick, event).unwrap_err();
        assert_eq!(e.exit_code(), 2);
        assert!(e.to_string().contains(message), "{e}");
    }
    // A scenario file changed since the batch is refused with both hashes.
    let scenario = dir.join("s.json");
    std::fs::write(&scenario, cll_lab::builtin::builtin("lotz-8").unwrap().text).unwrap();
    let other = dir.join("c.jsonl");
    let ok = std::process::Command::new(env!("CARGO_BIN_EXE_cll"))
        .args(["batch", scenario.to_str().unwrap(), "--runs", "1", "--out", other.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(ok.status.success());
    let edited =
        std::fs::read_to_string(&scenario).unwrap().replace("\"mutation_rate\": 0.125", "\"mutation_rate\": 0.25");
    std::fs::write(&scenario, edited).unwrap();
    let e = cll_lab::ui::open_from(&other, Pick::Run(0), None).unwrap_err();
    assert!(e.to_string().contains("has changed since the batch (hash then"), "{e}");
    // A file holding two batches names both records of a run number; --line picks one.
    let mixed = dir.join("mixed.jsonl");
    let both = std::fs::read_to_string(&file).unwrap() + &std::fs::read_to_string(&other).unwrap();
    std::fs::write(&mixed, both).unwrap();
    let e = cll_lab::ui::open_from(&mixed, Pick::Run(0), None).unwrap_err();
    assert!(
        e.to_string().contains("holds 2 records of run 0 (lines 1, 4), from different batches; choose one with --line"),
        "{e}"
    );
    let app = cll_lab::ui::open_from(&mixed, Pick::Line(3), None).unwrap();
    assert_eq!(app.lead().setup().seed(), cll_lab::rng::run_seed(1, 2));
    let empty = dir.join("empty.jsonl");
    std::fs::write(&empty, "").unwrap();
    let e = cll_lab::ui::open_from(&empty, Pick::Run(0), None).unwrap_err();
    assert!(e.to_string().ends_with("empty.jsonl: holds no batch record"), "{e}");
    // A scenario named relative to the folder the batch ran in is found beside the batch file.
    let nested = dir.join("nested");
    std::fs::create_dir_all(&nested).unwrap();
    std::fs::write(nested.join("mine.json"), cll_lab::builtin::builtin("lotz-8").unwrap().text).unwrap();
    let ran = std::process::Command::new(env!("CARGO_BIN_EXE_cll"))
        .current_dir(&nested)
        .args(["batch", "mine.json", "--runs", "1", "--out", "m.jsonl"])
        .output()
        .unwrap();
    assert!(ran.status.success());
    let app = cll_lab::ui::open_from(&nested.join("m.jsonl"), Pick::Run(0), None).unwrap();
    assert_eq!(app.lead().setup().seed(), cll_lab::rng::run_seed(1, 0));
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The event loop on a terminal that claims an absurd size: the lab draws a corner of at most
/// `MAX_AREA`, so no frame buffer grows with the claim; keys still work, `q` quits.
#[test]
fn a_terminal_claiming_a_huge_size_gets_a_bounded_frame() {
    use crossterm::event::{Event, KeyCode, KeyEvent, KeyModifiers};
    struct Scripted(Vec<Event>);
    impl ui::Events for Scripted {
        fn next(&mut self, _: std::time::Duration) -> std::io::Result<Option<Event>> {
            Ok(if self.0.is_empty() { None } else { Some(self.0.remove(0)) })
        }
    }
    let key = |c| Event::Key(KeyEvent::new(KeyCode::Char(c), KeyModifiers::NONE));
    let mut events = Scripted(vec![Event::Resize(60_000, 60_000), key('e'), key('q')]);
    let mut terminal = ratatui::Terminal::new(ratatui::backend::TestBackend::new(80, 24)).unwrap();
    let mut app = uav();
    ui::event_loop(&mut terminal, &mut app, &mut events).unwrap();
    assert!(app.quit());
    assert_eq!(app.size(), ui::MAX_AREA);
    assert_eq!(moment(&app), at(1, 0));
}

/// The atlas of a batch in the lab: Enter on a state opens its strongest run at its event,
/// explained at the atlas' moment, the inspector's selection on that agent's pair in that
/// state, as `tui --from FILE --line L --event K` opens it; Backspace comes back to the atlas
/// as it was (not computed again), Enter there shows the same run at once, and q quits.
#[test]
fn enter_on_an_atlas_state_opens_its_strongest_run_on_its_pair() {
    use cll_lab::experiment::{atlas, explain::At};
    use cll_lab::ui::atlas::Explorer;
    use crossterm::event::{Event, KeyCode, KeyEvent, KeyModifiers};
    let key = |code| Event::Key(KeyEvent::new(code, KeyModifiers::NONE));
    let dir = std::env::temp_dir().join(format!("cll-atlas-open-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("b.jsonl");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_cll"))
        .args(["batch", "lotz-20", "--runs", "20", "--learner", "ea", "--memory", "ll", "--out"])
        .arg(&file)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let (records, _) = cll_lab::experiment::record::read_records(&[file.to_str().unwrap().into()], false).unwrap();
    let mut moved = false;
    for at in [At::Lowest, At::Drop] {
        let request = atlas::Request { subtask: None, layer: None, at, threads: Some(1), ..Default::default() };
        let prepared = atlas::prepare(&cll_lab::scenario::Registry::builtin(), &records, &request).unwrap();
        let built = prepared.build(&mut |_, _, _, _| {}, &std::sync::atomic::AtomicBool::new(false)).unwrap();
        let mut explorer =
            Explorer::built(prepared.heading().clone(), built.clone(), Budget::Unlimited { episodes_per_tick: 1 });
        explorer.handle(&Event::Resize(80, 24));
        // The third state: one whose strongest pair need not be the inspector's first row.
        for _ in 0..2 {
            explorer.handle(&key(KeyCode::Down));
        }
        let state = built.states[2].clone();
        assert_eq!(explorer.screen().selected_state(), Some(&state));
        explorer.handle(&key(KeyCode::Enter));
        // Never silent: the replay that finds the run's events says so before its first slice.
        let opening = explorer.screen().opening().cloned().expect("the run is being opened");
        assert_eq!((opening.run, opening.event, opening.done), (state.strongest.source.run, state.strongest.event, 0));
        let mut terminal = ratatui::Terminal::new(ratatui::backend::TestBackend::new(80, 24)).unwrap();
        terminal.draw(|f| explorer.draw(f)).unwrap();
        let frame = format!("{}", terminal.backend());
        let told = format!("opening run {} at event {}: replaying", opening.run, opening.event);
        assert!(frame.lines().last().unwrap().contains(&told), "{frame}");
        for _ in 0..10 {
            explorer.take_news();
            explorer.tick(std::time::Instant::now());
            if explorer.run().is_some() {
                break;
            }
        }
        let m = &state.strongest;
        let app = explorer.run().expect("the run opened");
        assert_eq!(app.lead().setup().seed(), m.source.seed);
        let Some(cll_lab::ui::app::Overlay::Inspect { event, explained, selected, moment, .. }) = app.overlays().last()
        else {
            panic!("no inspector")
        };
        // The same event and moment as `tui --from FILE --line L --event K --at …` opens.
        let direct = cll_lab::ui::open_from_at(&file, Pick::Line(m.source.line), Some(m.event), at).unwrap();
        let Some(cll_lab::ui::app::Overlay::Inspect { event: e2, moment: m2, explained: x2, .. }) =
            direct.overlays().last()
        else {
            panic!("no inspector")
        };
        assert_eq!((event, moment, explained.pairs.len()), (e2, m2, x2.pairs.len()));
        assert_eq!(direct.lead().moment(), app.lead().moment());
        let pair = &explained.pairs[*selected];
        assert_eq!((pair.agent, pair.state), (0, state.state), "the inspector is on the state's pair");
        assert!((pair.restored_score - explained.unrestored_score) >= 0.0);
        assert_eq!(app.selected(), Some(state.state), "the memory panels follow it");
        moved |= *selected > 0;
        let mut terminal = ratatui::Terminal::new(ratatui::backend::TestBackend::new(80, 24)).unwrap();
        terminal.draw(|f| explorer.draw(f)).unwrap();
        let frame = format!("{}", terminal.backend());
        assert!(frame.lines().next().unwrap().contains("Backspace: atlas"), "{frame}");
        let moment = if at == At::Lowest { "Event at its lowest" } else { "Event at its onset" };
        assert!(frame.contains(moment) && frame.contains(&format!("▸ #{0} bit {0}:", state.state)), "{frame}");
        // Backspace comes back to the atlas, its selection kept; Enter shows the run again at once.
        explorer.handle(&key(KeyCode::Backspace));
        assert!(explorer.run().is_none());
        assert_eq!(explorer.screen().selected_state(), Some(&state));
        assert_eq!(explorer.screen().atlas(), Some(&built));
        explorer.handle(&key(KeyCode::Enter));
        explorer.take_news();
        assert!(explorer.run().is_some(), "the kept run is shown without a replay");
        explorer.handle(&key(KeyCode::Char('q')));
        assert!(explorer.quit());
    }
    assert!(moved, "the state's pair was never below the inspector's first row");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The atlas' build looks at its stop flag before each run: once set, no run starts.
#[test]
fn an_atlas_told_to_stop_starts_no_run() {
    use cll_lab::experiment::{atlas, explain::At};
    let dir = std::env::temp_dir().join(format!("cll-atlas-stop-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("b.jsonl");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_cll"))
        .args(["batch", "lotz-8", "--runs", "3", "--out"])
        .arg(&file)
        .output()
        .unwrap();
    assert!(out.status.success());
    let (records, _) = cll_lab::experiment::record::read_records(&[file.to_str().unwrap().into()], false).unwrap();
    let request = atlas::Request { subtask: None, layer: None, at: At::Lowest, threads: Some(1), ..Default::default() };
    let prepared = atlas::prepare(&cll_lab::scenario::Registry::builtin(), &records, &request).unwrap();
    let mut told = 0;
    // Told once, before the first run (0 done); no run done after it.
    let e =
        prepared.build(&mut |done, _, _, _| told += 1 + done, &std::sync::atomic::AtomicBool::new(true)).unwrap_err();
    assert!(e.to_string().contains("stopped before its end"), "{e}");
    assert_eq!(told, 1);
    // The screen's worker: its progress comes as news, the atlas at the end.
    let mut explorer =
        cll_lab::ui::atlas::Explorer::start(prepared, Budget::Unlimited { episodes_per_tick: 1 }).unwrap();
    let start = std::time::Instant::now();
    while explorer.screen().atlas().is_none() && start.elapsed() < std::time::Duration::from_secs(60) {
        explorer.take_news();
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
    assert_eq!(explorer.screen().atlas().map(|a| a.runs), Some(3));
    std::fs::remove_dir_all(&dir).unwrap();
}
