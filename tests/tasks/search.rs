//! Checks of the Path planning chapter's tasks: tiny graphs, traces and grids worked by hand.

/// `assert_eq!` with the message first, then what the function gave and what the task expects.
macro_rules! same {
    ($got:expr, $want:expr, $($what:tt)+) => {{
        let (got, want) = (&$got, &$want);
        assert!(*got == *want, "{}: got {:?}, expected {:?}", format!($($what)+), got, want);
    }};
}

/// A graph by hand: nodes s0, s1, …, `edges` as (u, v, cost), h per node.
fn graph(
    n: usize,
    edges: &[(usize, usize, f64)],
    directed: bool,
    h: &[f64],
    goal: usize,
) -> uas::search::Graph {
    let mut adjacency = vec![Vec::new(); n];
    for &(u, v, c) in edges {
        adjacency[u].push((v, c));
        if !directed {
            adjacency[v].push((u, c));
        }
    }
    for list in &mut adjacency {
        list.sort_by_key(|&(v, _)| v);
    }
    uas::search::Graph {
        names: (0..n).map(|i| format!("s{i}")).collect(),
        adjacency,
        heuristic: h.to_vec(),
        positions: None,
        start: 0,
        goal,
        directed,
        edges: edges.to_vec(),
    }
}

mod relax {
    use uas::search::Outcome;
    use uas::search::engine::{Seen, relax};

    #[track_caller]
    fn expect(seen: Seen, g: f64, improve: bool, want: Outcome, what: &str) {
        let got = relax(seen, g, improve);
        assert!(
            got == want,
            "{what}: relax({seen:?}, g = {g}, improve = {improve}) gave {got:?}, expected {want:?}"
        );
    }

    #[test]
    fn a_node_never_seen_is_new() {
        expect(Seen::Unseen, 5.0, true, Outcome::New, "s6 was never seen: it goes into the frontier");
        expect(
            Seen::Unseen,
            5.0,
            false,
            Outcome::New,
            "s6 was never seen: it goes into the frontier (also without improve)",
        );
    }

    #[test]
    fn a_cheaper_way_replaces_an_open_entry() {
        expect(
            Seen::Open { g: 9.8 },
            7.0,
            true,
            Outcome::Improved { old_g: 9.8 },
            "s6 waits in the frontier with g = 9.8 and the new way costs 7: Dijkstra replaces its entry",
        );
    }

    #[test]
    fn a_dearer_or_equal_way_keeps_the_older_entry() {
        expect(
            Seen::Open { g: 5.0 },
            6.0,
            true,
            Outcome::InFrontier { g: 5.0 },
            "s6 waits with g = 5 and the new way costs 6: the entry with g = 5 stays",
        );
        expect(
            Seen::Open { g: 5.0 },
            5.0,
            true,
            Outcome::InFrontier { g: 5.0 },
            "s6 waits with g = 5 and the new way costs 5 too: a tie keeps the older entry",
        );
        expect(
            Seen::Open { g: 1.1 + 2.2 },
            3.3,
            true,
            Outcome::InFrontier { g: 1.1 + 2.2 },
            "s6 waits with g = 1.1 + 2.2 (3.3000000000000003 in floating point) and the new way costs 3.3: \
             equal to rounding (compare on the grid of 1e-9), and a tie keeps the older entry",
        );
        expect(
            Seen::Open { g: 3.3 },
            1.1 + 2.2,
            true,
            Outcome::InFrontier { g: 3.3 },
            "s6 waits with g = 3.3 and the new way costs 1.1 + 2.2 (3.3000000000000003 in floating point): \
             a tie to rounding, and a tie keeps the older entry",
        );
    }

    #[test]
    fn an_expanded_node_stays_closed_unless_strictly_cheaper() {
        expect(
            Seen::Closed { g: 9.8 },
            12.0,
            true,
            Outcome::Expanded,
            "s6 is closed with g = 9.8 and the new way costs 12: nothing changes",
        );
        expect(
            Seen::Closed { g: 9.8 },
            9.8,
            true,
            Outcome::Expanded,
            "s6 is closed with g = 9.8 and the new way costs 9.8 too: a tie reopens nothing",
        );
        expect(
            Seen::Closed { g: 1.1 + 2.2 },
            3.3,
            true,
            Outcome::Expanded,
            "s6 is closed with g = 1.1 + 2.2 (3.3000000000000003 in floating point) and the new way costs 3.3: \
             equal to rounding, a tie reopens nothing",
        );
        expect(
            Seen::Closed { g: 9.8 },
            8.0,
            true,
            Outcome::Reopened { old_g: 9.8 },
            "s6 is closed with g = 9.8 and the new way costs 8: with improve it is reopened",
        );
    }

    #[test]
    fn without_improve_nothing_is_replaced() {
        expect(
            Seen::Open { g: 9.8 },
            7.0,
            false,
            Outcome::InFrontier { g: 9.8 },
            "breadth-first or greedy (improve = false): s6 keeps its entry with g = 9.8 though the new way costs 7",
        );
        expect(
            Seen::Closed { g: 9.8 },
            7.0,
            false,
            Outcome::Expanded,
            "breadth-first or greedy (improve = false): s6 is closed and stays closed",
        );
    }
}

mod stale_entry {
    use uas::search::engine::{Seen, is_stale};

    #[track_caller]
    fn expect(seen: Seen, g: f64, improve: bool, want: bool, what: &str) {
        let got = is_stale(seen, g, improve);
        let word = |b: bool| if b { "stale (skip it)" } else { "live (take it)" };
        assert!(
            got == want,
            "{what}: is_stale({seen:?}, entry g = {g}, improve = {improve}) said {}, expected {}",
            word(got),
            word(want)
        );
    }

    #[test]
    fn an_entry_of_an_expanded_node_is_stale() {
        expect(
            Seen::Closed { g: 7.0 },
            9.8,
            true,
            true,
            "s6 was expanded with g = 7; its older entry with g = 9.8 comes out of the heap",
        );
        expect(
            Seen::Closed { g: 7.0 },
            7.0,
            true,
            true,
            "s6 was expanded with g = 7 and another entry with g = 7 comes out: it is expanded already",
        );
        expect(
            Seen::Closed { g: 2.0 },
            2.0,
            false,
            true,
            "breadth-first (improve = false): s6 is expanded, an entry of it comes out again",
        );
    }

    #[test]
    fn a_replaced_entry_is_stale_under_improve() {
        expect(
            Seen::Open { g: 7.0 },
            9.8,
            true,
            true,
            "Dijkstra: s6 was pushed with g = 9.8, then replaced by a way of g = 7; the entry with 9.8 is left over",
        );
        expect(
            Seen::Open { g: 3.0 },
            4.5,
            true,
            true,
            "A*: s6 now has g = 3; its entry pushed with g = 4.5 is left over",
        );
    }

    #[test]
    fn the_entry_a_node_holds_is_live() {
        expect(
            Seen::Open { g: 7.0 },
            7.0,
            true,
            false,
            "Dijkstra: s6 waits with g = 7 and this is its entry with g = 7: expand it",
        );
        expect(Seen::Open { g: 0.0 }, 0.0, true, false, "the start's entry, g = 0: expand it");
    }

    #[test]
    fn without_improve_an_open_node_is_live() {
        expect(
            Seen::Open { g: 5.0 },
            9.8,
            false,
            false,
            "a stack (improve = false): s6 is open with its newest g = 5; an entry with g = 9.8 is not left over",
        );
        expect(
            Seen::Open { g: 3.0 },
            3.0,
            false,
            false,
            "breadth-first or greedy (improve = false): s6's one entry, g = 3",
        );
    }
}

mod stack_push {
    use uas::search::engine::{Seen, stack_push};
    use uas::search::{Order, Outcome};

    const SUCCESSORS: [(usize, f64); 3] = [(1, 2.0), (3, 1.5), (5, 4.0)];

    fn unseen(_: usize) -> Seen {
        Seen::Unseen
    }

    fn nodes(pushes: &[(usize, f64, Outcome)]) -> Vec<usize> {
        pushes.iter().map(|p| p.0).collect()
    }

    #[track_caller]
    fn expect_order(order: Order, want: [usize; 3], what: &str) {
        let got = nodes(&stack_push(&SUCCESSORS, order, unseen));
        assert!(
            got == want,
            "push order of the successors s1, s3, s5 with {order:?}: {what}: got {got:?}, expected {want:?}"
        );
    }

    #[test]
    fn lowest_first_pushes_the_list_reversed() {
        expect_order(Order::Lowest, [5, 3, 1], "s1 must be pushed last, so that it is taken first");
    }

    #[test]
    fn highest_first_pushes_the_list_as_it_is() {
        expect_order(Order::Highest, [1, 3, 5], "s5 must be pushed last, so that it is taken first");
    }

    #[test]
    fn each_successor_says_what_becomes_of_it() {
        let seen = |v: usize| match v {
            1 => Seen::Closed { g: 2.0 },
            3 => Seen::Open { g: 6.0 },
            _ => Seen::Unseen,
        };
        // Looked up by node, so that a wrong push order does not hide a right outcome.
        let got = stack_push(&SUCCESSORS, Order::Lowest, seen);
        same!(
            got.len(),
            3,
            "the number of successors listed: every one once, the expanded ones too ({got:?})"
        );
        for want in [(5, 4.0, Outcome::New), (3, 1.5, Outcome::Repushed), (1, 2.0, Outcome::Expanded)] {
            let why = match want.2 {
                Outcome::New => "never seen: New",
                Outcome::Repushed => "on the stack already: Repushed (pushed again)",
                _ => "expanded: Expanded (listed in its place, not pushed)",
            };
            let mine = got.iter().find(|p| p.0 == want.0);
            assert!(
                mine == Some(&want),
                "successor s{} is {why}, with its edge cost {}: got {mine:?}, expected {want:?}",
                want.0,
                want.1
            );
        }
    }
}

mod walk_back {
    use uas::search::engine::{NO_PARENT, walk_back};

    #[test]
    fn the_path_runs_from_the_start_to_the_goal() {
        // s3 was reached from s2, s2 from s1, s1 from the start s0.
        let parent = [NO_PARENT, 0, 1, 2];
        same!(
            walk_back(&parent, 3),
            [0, 1, 2, 3],
            "parents s3 → s2 → s1 → s0 (the start): the path is listed from the start to the goal"
        );
    }

    #[test]
    fn nodes_off_the_path_do_not_appear() {
        // The start is s3; s0 and s2 were reached from it, s1 from s0, s4 from s2.
        let parent = [3, 0, 3, NO_PARENT, 2];
        same!(
            walk_back(&parent, 1),
            [3, 0, 1],
            "the path to s1 when the start is s3: s3 → s0 → s1, and no other node"
        );
        same!(walk_back(&parent, 4), [3, 2, 4], "the path to s4 when the start is s3: s3 → s2 → s4");
    }

    #[test]
    fn the_start_alone_when_it_is_the_goal() {
        let parent = [NO_PARENT, 0, 0];
        same!(walk_back(&parent, 0), [0], "the goal s0 is the start: the path is [s0] alone");
    }
}

mod path_cost {
    use crate::close;
    use uas::search::SearchSpace;
    use uas::search::engine::path_cost;

    /// Four nodes, one-way edges (from, to, cost); 1 → 3 twice, the cheaper listed second, and
    /// 3 → 1 twice, the cheaper listed first.
    struct Roads;
    const EDGES: [(usize, usize, f64); 9] = [
        (0, 1, 1.5),
        (1, 2, 2.25),
        (2, 3, 0.5),
        (0, 2, 4.0),
        (2, 0, 4.0),
        (1, 3, 7.0),
        (1, 3, 6.0),
        (3, 1, 2.0),
        (3, 1, 5.0),
    ];
    impl SearchSpace for Roads {
        fn node_count(&self) -> usize {
            4
        }
        fn successors(&self, node: usize, mut visit: impl FnMut(usize, f64)) {
            for &(u, v, c) in &EDGES {
                if u == node {
                    visit(v, c);
                }
            }
        }
        fn heuristic(&self, _node: usize) -> f64 {
            0.0
        }
        fn name(&self, node: usize) -> String {
            format!("s{node}")
        }
    }

    #[track_caller]
    fn costs(path: &[usize], want: f64, what: &str) {
        match path_cost(&Roads, path) {
            Some(got) => close(got, want, 1e-12, &format!("path {path:?}: its cost ({what})")),
            None => panic!("path {path:?}: got None, expected the cost {want} ({what})"),
        }
    }

    #[track_caller]
    fn no_cost(path: &[usize], what: &str) {
        let got = path_cost(&Roads, path);
        assert!(got.is_none(), "path {path:?}: got {got:?}, expected None ({what})");
    }

    #[test]
    fn the_edge_costs_add_up() {
        costs(&[0, 1, 2, 3], 4.25, "1.5 + 2.25 + 0.5, three edges");
        costs(&[0, 2, 3], 4.5, "4 + 0.5: fewer edges, dearer roads");
        costs(&[0, 2, 0, 1], 9.5, "4 + 4 + 1.5: a road driven twice counts twice");
    }

    #[test]
    fn one_node_costs_nothing_and_no_path_has_no_cost() {
        costs(&[2], 0.0, "the start is the goal: no edge, cost 0");
        no_cost(&[], "an empty list is no path");
    }

    #[test]
    fn a_step_that_is_no_edge_has_no_cost() {
        no_cost(&[0, 3], "s0 and s3 are not neighbours");
        no_cost(&[0, 1, 2, 3, 2], "the roads are one-way here: 2 → 3 is an edge, 3 → 2 is not");
    }

    #[test]
    fn the_cheapest_of_two_parallel_edges() {
        costs(&[0, 1, 3], 7.5, "1.5 + 6: s1 lists s3 twice, at 7 and then at 6, and the cheaper counts");
        costs(&[3, 1], 2.0, "s3 lists s1 twice, at 2 and then at 5: the cheaper counts, listed first or not");
    }
}

mod open_list_order {
    use std::cmp::Ordering;
    use uas::search::engine::{Candidate, open_list_order};

    #[track_caller]
    fn expect(a: Candidate, b: Candidate, want: Ordering, what: &str) {
        let got = open_list_order(&a, &b);
        assert!(
            got == want,
            "{what}: open_list_order(a, b) with a = {a:?}, b = {b:?} gave {got:?}, expected {want:?} \
             (Less: a is taken first)"
        );
    }

    fn c(node: usize, g: f64, key: f64) -> Candidate {
        Candidate { node, g, key }
    }

    #[test]
    fn the_smaller_key_is_taken_first() {
        expect(
            c(4, 1.0, 3.0),
            c(2, 1.0, 5.0),
            Ordering::Less,
            "key 3 against key 5: the smaller key is taken first",
        );
        expect(
            c(2, 1.0, 5.0),
            c(4, 1.0, 3.0),
            Ordering::Greater,
            "key 5 against key 3: the other one is taken first",
        );
        expect(
            c(4, 9.0, 3.0),
            c(2, 0.0, 5.0),
            Ordering::Less,
            "key 3 (g 9) against key 5 (g 0): the key decides first, not g",
        );
    }

    #[test]
    fn equal_keys_go_to_the_larger_g() {
        expect(
            c(1, 2.0, 7.0),
            c(6, 5.0, 7.0),
            Ordering::Greater,
            "both keys 7, g 2 against g 5: the larger g (the deeper node) first",
        );
        expect(
            c(6, 5.0, 7.0),
            c(1, 2.0, 7.0),
            Ordering::Less,
            "both keys 7, g 5 against g 2: the larger g first",
        );
    }

    #[test]
    fn equal_keys_and_g_go_to_the_lower_node() {
        expect(
            c(4, 2.0, 7.0),
            c(2, 2.0, 7.0),
            Ordering::Greater,
            "s4 against s2, same key and g: the lower node number first",
        );
        expect(
            c(2, 2.0, 7.0),
            c(4, 2.0, 7.0),
            Ordering::Less,
            "s2 against s4, same key and g: the lower node number first",
        );
        expect(c(2, 2.0, 7.0), c(2, 2.0, 7.0), Ordering::Equal, "the same entry twice");
    }

    #[test]
    fn keys_equal_to_rounding_are_ties() {
        // 1.1 + 2.2 is 3.3000000000000003 in floating point: equal to 3.3 on the grid of 1e-9.
        expect(
            c(0, 1.0, 3.3),
            c(1, 3.0, 1.1 + 2.2),
            Ordering::Greater,
            "keys 3.3 and 1.1 + 2.2 are equal to rounding, so the larger g (3 against 1) decides, not the key",
        );
        expect(
            c(1, 3.3, 5.0),
            c(3, 1.1 + 2.2, 5.0),
            Ordering::Less,
            "keys equal, g 3.3 and 1.1 + 2.2 equal to rounding: the lower node number (s1) decides, not g",
        );
    }
}

mod closed_and_terminal {
    use uas::search::engine::{Generated, Step};
    use uas::search::{Algorithm, Outcome, SearchResult, Trace};

    fn step(node: usize, parent: Option<usize>, goal: bool, successors: &[(usize, Outcome)]) -> Step {
        Step {
            node,
            parent,
            g: 0.0,
            layer: 0,
            value: 0.0,
            goal,
            successors: successors
                .iter()
                .map(|&(node, outcome)| Generated { node, g: 0.0, value: 0.0, outcome })
                .collect(),
            frontier: vec![],
        }
    }

    fn traced(algorithm: Algorithm, steps: Vec<Step>) -> Trace {
        let n = 6;
        Trace {
            algorithm,
            names: (0..n).map(|i| format!("s{i}")).collect(),
            heuristic: vec![0.0; n],
            start: 0,
            goal: 3,
            container: "queue",
            value_name: "layer",
            steps,
            result: SearchResult {
                path: None,
                cost: 0.0,
                expanded: 0,
                generated: 0,
                reopened: 0,
                max_frontier: 0,
            },
        }
    }

    /// Breadth-first on the square s0–s1, s0–s2, s1–s3, s2–s3 to s3.
    fn square() -> Trace {
        use Outcome::*;
        traced(
            Algorithm::Bfs,
            vec![
                step(0, None, false, &[(1, New), (2, New)]),
                step(1, Some(0), false, &[(0, Expanded), (3, New)]),
                step(2, Some(0), false, &[(0, Expanded), (3, InFrontier { g: 0.0 })]),
                step(3, Some(1), true, &[]),
            ],
        )
    }

    #[test]
    fn one_entry_per_step() {
        let books = square().bookkeeping();
        same!(books.len(), 4, "a trace of 4 steps (the last takes the goal) needs 4 bookkeeping entries");
    }

    #[test]
    fn the_closed_list_grows_in_expansion_order_without_the_goal() {
        let books = square().bookkeeping();
        let want: [&[(usize, Option<usize>)]; 4] = [
            &[(0, None)],
            &[(0, None), (1, Some(0))],
            &[(0, None), (1, Some(0)), (2, Some(0))],
            &[(0, None), (1, Some(0)), (2, Some(0))],
        ];
        for (i, (book, want)) in books.iter().zip(want).enumerate() {
            let note =
                if i == 3 { " (step 4 takes the goal s3: taken, not expanded, so not closed)" } else { "" };
            same!(book.closed, want, "closed (node, parent) after step {}{note}", i + 1);
        }
    }

    #[test]
    fn terminal_nodes_added_nothing_to_the_frontier() {
        let books = square().bookkeeping();
        let want: [&[usize]; 4] = [&[], &[], &[2], &[2]];
        for (i, (book, want)) in books.iter().zip(want).enumerate() {
            same!(
                book.terminal,
                want,
                "terminal after step {}: s2 is terminal once expanded (s0 already expanded, s3 already queued: \
                 it added nothing), s0 and s1 are not (they queued new nodes)",
                i + 1
            );
        }
        use Outcome::*;
        let dead_end = traced(
            Algorithm::DfsLowest,
            vec![
                step(0, None, false, &[(4, New)]),
                step(4, Some(0), false, &[]),
                step(3, Some(0), true, &[]),
            ],
        );
        same!(
            dead_end.bookkeeping()[1].terminal,
            [4],
            "terminal after step 2: s4 has no successors at all, so it added nothing: terminal"
        );
    }

    #[test]
    fn a_reopened_node_is_listed_again_only_from_another_parent() {
        use Outcome::*;
        let astar = traced(
            Algorithm::AStar,
            vec![
                step(0, None, false, &[(1, New), (2, New)]),
                step(1, Some(0), false, &[(0, Expanded), (4, New)]),
                step(4, Some(1), false, &[(1, Expanded), (5, New)]),
                step(2, Some(0), false, &[(0, Expanded), (1, Reopened { old_g: 0.0 })]),
                step(1, Some(2), false, &[(2, Expanded), (4, Reopened { old_g: 0.0 })]),
                step(4, Some(1), false, &[(1, Expanded), (5, Improved { old_g: 0.0 })]),
                step(5, Some(4), false, &[(4, Expanded), (3, New)]),
                step(3, Some(5), true, &[]),
            ],
        );
        let books = astar.bookkeeping();
        same!(
            books[4].closed,
            [(0, None), (1, Some(0)), (4, Some(1)), (2, Some(0)), (1, Some(2))],
            "closed after step 5: s1, reopened and expanded again from another parent (s2), is listed once more"
        );
        same!(
            books[5].closed,
            [(0, None), (1, Some(0)), (4, Some(1)), (2, Some(0)), (1, Some(2))],
            "closed after step 6: s4, reopened and expanded again from the same parent (s1), is not listed again"
        );
        same!(
            books[7].closed,
            [(0, None), (1, Some(0)), (4, Some(1)), (2, Some(0)), (1, Some(2)), (5, Some(4))],
            "closed after step 8 (the goal s3, not expanded)"
        );
    }
}

mod true_costs {
    use crate::close;
    use uas::search::heuristic::true_costs_to_goal;

    #[track_caller]
    fn expect(got: &[Option<f64>], want: &[Option<f64>], why: &[&str]) {
        same!(got.len(), want.len(), "the number of h* values: one per node");
        for (n, ((g, w), why)) in got.iter().zip(want).zip(why).enumerate() {
            match (g, w) {
                (Some(g), Some(w)) => close(*g, *w, 1e-9, &format!("h*(s{n}), {why}")),
                _ => assert!(g == w, "h*(s{n}), {why}: got {g:?}, expected {w:?}"),
            }
        }
    }

    #[test]
    fn costs_follow_the_cheapest_path() {
        // s0–s1 (2), s1–s2 (3), s0–s2 (10), s2–s3 (1); goal s3.
        let g = super::graph(4, &[(0, 1, 2.0), (1, 2, 3.0), (0, 2, 10.0), (2, 3, 1.0)], false, &[0.0; 4], 3);
        expect(
            &true_costs_to_goal(&g),
            &[Some(6.0), Some(4.0), Some(1.0), Some(0.0)],
            &[
                "s0 → s1 → s2 → s3 = 2 + 3 + 1, cheaper than the direct s0 → s2 → s3 = 11",
                "s1 → s2 → s3 = 3 + 1",
                "the edge s2 → s3",
                "the goal itself: 0",
            ],
        );
    }

    #[test]
    fn an_unreachable_node_has_none() {
        // s4–s5 are cut off from the goal s3.
        let g = super::graph(6, &[(0, 1, 2.0), (1, 3, 1.0), (4, 5, 1.0)], false, &[0.0; 6], 3);
        let got = true_costs_to_goal(&g);
        expect(
            &got,
            &[Some(3.0), Some(1.0), None, Some(0.0), None, None],
            &[
                "s0 → s1 → s3 = 2 + 1",
                "the edge s1 → s3",
                "s2 has no edge at all: the goal cannot be reached, None",
                "the goal itself: 0",
                "s4 is joined only to s5: the goal cannot be reached, None",
                "s5 is joined only to s4: the goal cannot be reached, None",
            ],
        );
    }

    #[test]
    fn directed_edges_are_followed_their_own_way() {
        // One-way edges s0 → s1 (1), s1 → s2 (1), s2 → s0 (5), s0 → s3 (1); goal s0.
        let g = super::graph(4, &[(0, 1, 1.0), (1, 2, 1.0), (2, 0, 5.0), (0, 3, 1.0)], true, &[0.0; 4], 0);
        expect(
            &true_costs_to_goal(&g),
            &[Some(0.0), Some(6.0), Some(5.0), None],
            &[
                "the goal itself: 0",
                "s1 → s2 → s0 = 1 + 5 (the edge s0 → s1 is one way: s1 cannot go back along it)",
                "the edge s2 → s0",
                "s3 has only the edge s0 → s3 into it, none out: the goal cannot be reached, None",
            ],
        );
    }
}

mod consistency {
    use crate::close;
    use uas::search::heuristic::{EdgeViolation, inconsistent_edges};

    fn edges(v: &[EdgeViolation]) -> Vec<(usize, usize)> {
        v.iter().map(|e| (e.from, e.to)).collect()
    }

    #[test]
    fn a_violating_edge_is_reported_with_its_excess() {
        // s0–s1 costs 1, h(s0) = 5, h(s1) = 2: h(s0) > 1 + h(s1) by 2.
        let g = super::graph(2, &[(0, 1, 1.0)], false, &[5.0, 2.0], 1);
        let got = inconsistent_edges(&g);
        same!(
            edges(&got),
            [(0, 1)],
            "h = (5, 2) across s0–s1 of cost 1: only s0 → s1 breaks h(u) ≤ c + h(v)"
        );
        let e = &got[0];
        close(e.excess, 2.0, 1e-12, "the excess of s0 → s1, h(s0) − c − h(s1) = 5 − 1 − 2");
        close(e.cost, 1.0, 0.0, "the cost c of s0 → s1");
        close(e.h_from, 5.0, 0.0, "h_from of s0 → s1, h(s0)");
        close(e.h_to, 2.0, 0.0, "h_to of s0 → s1, h(s1)");
    }

    #[test]
    fn each_direction_is_checked_on_its_own() {
        // h(s1) = 3 > 1 + h(s0) = 1: the edge breaks consistency from s1 to s0, not from s0 to s1.
        let g = super::graph(2, &[(0, 1, 1.0)], false, &[0.0, 3.0], 0);
        same!(
            edges(&inconsistent_edges(&g)),
            [(1, 0)],
            "h = (0, 3) across the undirected s0–s1 of cost 1: the violation is s1 → s0 (each direction is an edge)"
        );
    }

    #[test]
    fn an_equality_is_no_violation() {
        let g = super::graph(2, &[(0, 1, 1.0)], false, &[3.0, 2.0], 1);
        same!(edges(&inconsistent_edges(&g)), [], "h(s0) = 3 = c + h(s1) = 1 + 2: equality is consistent");
        // 0.9 − 0.6 − 0.3 is 5.6e-17 in floating point, and 0.9 > 0.6 + 0.3 holds there: rounding.
        let g = super::graph(2, &[(0, 1, 0.6)], false, &[0.9, 0.3], 1);
        same!(
            edges(&inconsistent_edges(&g)),
            [],
            "h(s0) = 0.9, c = 0.6, h(s1) = 0.3: the excess 0.9 − 0.6 − 0.3 is rounding (above 0 in floating point, \
             but not above EPS = 1e-9), no violation"
        );
    }

    #[test]
    fn the_list_is_in_edge_order() {
        // s0–s1 (1), s0–s2 (1); h = (0, 4, 3): s1 → s0 and s2 → s0 break it.
        let g = super::graph(3, &[(0, 1, 1.0), (0, 2, 1.0)], false, &[0.0, 4.0, 3.0], 0);
        same!(
            edges(&inconsistent_edges(&g)),
            [(1, 0), (2, 0)],
            "h = (0, 4, 3), edges s0–s1 and s0–s2 of cost 1: the violations s1 → s0 then s2 → s0 (by u ascending)"
        );
    }
}

mod grid_neighbours {
    use uas::search::{Cell, Grid};

    fn neighbours(grid: &Grid, c: Cell) -> Vec<Cell> {
        let mut out = Vec::new();
        grid.neighbours(grid.index(c), |j| out.push(grid.cell(j)));
        out
    }

    #[test]
    fn an_inner_cell_of_a_flat_maze_has_four_in_order() {
        let g = Grid::open(3, 3, 1);
        same!(
            neighbours(&g, [1, 1, 0]),
            [[0, 1, 0], [2, 1, 0], [1, 0, 0], [1, 2, 0]],
            "the neighbours of the centre (1, 1) of an open 3 × 3 maze, in the order −x, +x, −y, +y (4-connected, no diagonals)"
        );
    }

    #[test]
    fn walls_are_not_neighbours() {
        let mut g = Grid::open(3, 3, 1);
        let wall = g.index([2, 1, 0]);
        g.walls[wall] = true;
        same!(
            neighbours(&g, [1, 1, 0]),
            [[0, 1, 0], [1, 0, 0], [1, 2, 0]],
            "the neighbours of (1, 1) with a wall at (2, 1): the wall is no neighbour"
        );
    }

    #[test]
    fn no_neighbour_beyond_the_edge() {
        let g = Grid::open(3, 3, 1);
        same!(
            neighbours(&g, [0, 0, 0]),
            [[1, 0, 0], [0, 1, 0]],
            "the neighbours of the corner (0, 0) of a 3 × 3 maze"
        );
        same!(
            neighbours(&g, [2, 0, 0]),
            [[1, 0, 0], [2, 1, 0]],
            "the neighbours of (2, 0) on the right edge: index + 1 would be (0, 1), on the other side, not a neighbour"
        );
        same!(
            neighbours(&g, [0, 2, 0]),
            [[1, 2, 0], [0, 1, 0]],
            "the neighbours of (0, 2) on the top edge: nothing above y = 2, nothing left of x = 0"
        );
    }

    #[test]
    fn a_layered_maze_is_six_connected() {
        let g = Grid::open(3, 3, 3);
        same!(
            neighbours(&g, [1, 1, 1]),
            [[0, 1, 1], [2, 1, 1], [1, 0, 1], [1, 2, 1], [1, 1, 0], [1, 1, 2]],
            "the neighbours of the centre (1, 1, 1) of an open 3 × 3 × 3 maze, in the order −x, +x, −y, +y, −z, +z"
        );
        same!(
            neighbours(&g, [1, 1, 2]),
            [[0, 1, 2], [2, 1, 2], [1, 0, 2], [1, 2, 2], [1, 1, 1]],
            "the neighbours of (1, 1, 2) in the top layer: nothing above z = 2"
        );
        same!(
            neighbours(&g, [1, 2, 0]),
            [[0, 2, 0], [2, 2, 0], [1, 1, 0], [1, 2, 1]],
            "the neighbours of (1, 2, 0) on the top row of the bottom layer: index + nx would be (1, 0, 1), \
             in the next layer, not a neighbour"
        );
    }
}

mod path_corners {
    use uas::search::Grid;
    use uas::search::maze::corners;

    fn path(grid: &Grid, cells: &[[usize; 3]]) -> Vec<usize> {
        cells.iter().map(|&c| grid.index(c)).collect()
    }

    #[test]
    fn a_straight_path_has_only_its_ends() {
        let g = Grid::open(4, 4, 1);
        let p = path(&g, &[[0, 0, 0], [1, 0, 0], [2, 0, 0], [3, 0, 0]]);
        same!(
            corners(&g, &p),
            [[0, 0, 0], [3, 0, 0]],
            "the straight path (0, 0) → (3, 0): the start and the goal"
        );
    }

    #[test]
    fn every_turn_is_a_corner() {
        let g = Grid::open(4, 4, 1);
        let p = path(&g, &[[0, 0, 0], [1, 0, 0], [2, 0, 0], [2, 1, 0], [2, 2, 0], [3, 2, 0]]);
        same!(
            corners(&g, &p),
            [[0, 0, 0], [2, 0, 0], [2, 2, 0], [3, 2, 0]],
            "the path (0, 0) → (2, 0) → (2, 2) → (3, 2): it turns at (2, 0) and (2, 2)"
        );
    }

    #[test]
    fn a_climb_is_a_corner() {
        let g = Grid::open(2, 1, 3);
        let p = path(&g, &[[0, 0, 0], [0, 0, 1], [0, 0, 2], [1, 0, 2]]);
        same!(
            corners(&g, &p),
            [[0, 0, 0], [0, 0, 2], [1, 0, 2]],
            "the path up from (0, 0, 0) to (0, 0, 2), then along +x: the top of the climb is a corner"
        );
    }

    #[test]
    fn short_paths() {
        let g = Grid::open(4, 4, 1);
        same!(
            corners(&g, &path(&g, &[[1, 1, 0]])),
            [[1, 1, 0]],
            "a path of one cell (start = goal): that cell once"
        );
        same!(
            corners(&g, &path(&g, &[[1, 1, 0], [1, 2, 0]])),
            [[1, 1, 0], [1, 2, 0]],
            "a path of one move: its two cells"
        );
    }
}

mod tree_layers {
    use uas::search::engine::Step;
    use uas::search::{Algorithm, SearchResult, Trace};

    /// A trace whose steps take these (node, layer, goal) in this order; nothing else of it is read.
    fn taken(steps: &[(usize, usize, bool)]) -> Trace {
        let n = 8;
        Trace {
            algorithm: Algorithm::Bfs,
            names: (0..n).map(|i| format!("s{i}")).collect(),
            heuristic: vec![0.0; n],
            start: 0,
            goal: 7,
            container: "queue",
            value_name: "layer",
            steps: steps
                .iter()
                .map(|&(node, layer, goal)| Step {
                    node,
                    parent: None,
                    g: 0.0,
                    layer,
                    value: layer as f64,
                    goal,
                    successors: vec![],
                    frontier: vec![],
                })
                .collect(),
            result: SearchResult {
                path: None,
                cost: 0.0,
                expanded: 0,
                generated: 0,
                reopened: 0,
                max_frontier: 0,
            },
        }
    }

    #[test]
    fn breadth_first_takes_the_layers_in_turn() {
        let t =
            taken(&[(0, 0, false), (1, 1, false), (2, 1, false), (3, 2, false), (5, 2, false), (7, 3, true)]);
        same!(
            t.layers(),
            vec![vec![0], vec![1, 2], vec![3, 5], vec![7]],
            "steps take s0 (layer 0), s1 s2 (layer 1), s3 s5 (layer 2), then the goal s7 (layer 3): the layers"
        );
    }

    #[test]
    fn depth_first_jumps_between_layers_and_each_keeps_its_order() {
        let t = taken(&[
            (0, 0, false),
            (2, 1, false),
            (4, 2, false),
            (6, 3, false),
            (1, 1, false),
            (3, 2, false),
            (7, 2, true),
        ]);
        same!(
            t.layers(),
            vec![vec![0], vec![2, 1], vec![4, 3, 7], vec![6]],
            "a depth-first order s0 s2 s4 s6 s1 s3 s7 at layers 0 1 2 3 1 2 2: each layer lists its nodes in the order taken \
             (not sorted), the goal s7 included"
        );
    }

    #[test]
    fn every_step_counts_and_the_index_is_the_layer() {
        let t = taken(&[(0, 0, false), (1, 1, false), (1, 1, false), (3, 3, true)]);
        same!(
            t.layers(),
            vec![vec![0], vec![1, 1], vec![], vec![3]],
            "s1 taken twice at layer 1, nothing at layer 2, s3 at layer 3: s1 listed twice, and an empty list for layer 2"
        );
        same!(taken(&[]).layers(), vec![Vec::<usize>::new()], "no steps: one empty list (layer 0)");
    }
}
