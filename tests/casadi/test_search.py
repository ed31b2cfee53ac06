"""Path-planning cross-check (report Part 4): the searches' printed answers against networkx.

Taken from the Rust side: the graph file every trace example reads
(examples/data/course-graph.toml) and the pinned text answers (snapshots/<example>.snap: the
`path:` and `path length:` lines, BFS's layers). networkx builds the graph itself from the file
and answers: the cheapest cost (Dijkstra's), the fewest edges (BFS's), every node's hop distance
from the start (BFS's layers), each printed path's own weight, and whether it is a path of the
graph at all. Greedy and DFS promise no optimum, so their paths are checked for being paths of
the graph with the printed length and cost.
"""

import re

import networkx as nx
import pytest

from pinned import ROOT, exercise_data, snapshot_text

COST_TOL = 5e-4  # the text prints costs with 3 decimals


def graph():
    data = exercise_data("course-graph.toml")
    g = nx.DiGraph() if data.get("directed", False) else nx.Graph()
    g.add_nodes_from(data["nodes"])
    for e in data["edge"]:
        a, b = e["between"]
        g.add_edge(a, b, weight=e["cost"])
    return data, g


def printed(example):
    """The path, its edge count and cost, and any layers, from the example's pinned text."""
    text = snapshot_text(f"{example}.snap")
    path = re.search(r"^path: (.+)$", text, re.M).group(1).split(" → ")
    edges, cost = re.search(r"^path length: (\d+) edges, cost (-?\d+\.\d+)$", text, re.M).groups()
    layers = {}
    if "layers of the search tree" in text:
        tail = text.split("layers of the search tree", 1)[1]
        for depth, nodes in re.findall(r"^\s+(\d+): (.+)$", tail, re.M):
            layers[int(depth)] = nodes.split()
    return path, int(edges), float(cost), layers


@pytest.mark.parametrize("example", ["dfs_trace", "dfs_trace_highest", "bfs_trace", "dijkstra_trace", "greedy_trace", "astar_trace"])
def test_every_printed_path_is_a_path_of_the_graph_with_its_printed_length_and_cost(example):
    data, g = graph()
    path, edges, cost, _ = printed(example)
    assert path[0] == data["start"] and path[-1] == data["goal"]
    assert nx.is_path(g, path), f"{example}: {path} is not a path of the graph"
    assert len(set(path)) == len(path), f"{example}: the path visits a node twice"
    assert edges == len(path) - 1
    assert nx.path_weight(g, path, "weight") == pytest.approx(cost, abs=COST_TOL)


def test_dijkstra_finds_the_cheapest_path():
    data, g = graph()
    path, _, cost, _ = printed("dijkstra_trace")
    assert cost == pytest.approx(nx.dijkstra_path_length(g, data["start"], data["goal"]), abs=COST_TOL)
    cheapest = [p for p in nx.all_shortest_paths(g, data["start"], data["goal"], weight="weight")]
    assert path in cheapest


def test_astar_cost_against_the_cheapest():
    """The report's heuristic overestimates at some nodes (the heuristic_check page), so A* is
    not promised the optimum; on this map it finds it anyway, as networkx's Dijkstra confirms."""
    data, g = graph()
    _, _, cost, _ = printed("astar_trace")
    assert cost == pytest.approx(nx.dijkstra_path_length(g, data["start"], data["goal"]), abs=COST_TOL)


def test_bfs_finds_the_fewest_edges_and_its_layers_are_hop_distances():
    data, g = graph()
    path, edges, _, layers = printed("bfs_trace")
    assert edges == nx.shortest_path_length(g, data["start"], data["goal"])
    hops = nx.single_source_shortest_path_length(g, data["start"])
    assert layers, "the BFS text prints its layers"
    for depth, nodes in layers.items():
        for n in nodes:
            assert hops[n] == depth, f"{n} is printed in layer {depth}, its hop distance is {hops[n]}"
