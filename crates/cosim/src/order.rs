//! The stepping order: the graph of which component drives which and of the direct
//! feedthrough inside each FMU, the longest chain of feedthrough (an algebraic loop is refused,
//! named), and the order Gauss-Seidel steps the components in (docs/simulate.md). The order
//! itself is pure: it is computed from the graph alone, without an FMU.

use std::collections::HashMap;
use std::sync::Arc;

use fmi2_schema::Causality;

use super::fmu::{self, Fmu};
use super::ssd::SystemStructure;
use super::wiring::Lookup;
use super::CosimError;

/// A variable of one component: (component, position in its FMU's description).
pub(crate) type Node = (usize, usize);

/// Which outputs of an FMU depend directly on which inputs (its ModelStructure, by input).
pub(crate) struct Feedthrough {
    /// Outputs whose dependencies the FMU does not list: they may depend on every input.
    from_every_input: Vec<usize>,
    by_input: HashMap<usize, Vec<usize>>,
}

impl Feedthrough {
    fn of(description: &fmu::ModelDescription) -> Feedthrough {
        let mut feedthrough = Feedthrough { from_every_input: Vec::new(), by_input: HashMap::new() };
        for (output, v) in description.variables.iter().enumerate().filter(|(_, v)| v.causality == Causality::Output) {
            match &v.depends_on {
                None => feedthrough.from_every_input.push(output),
                Some(inputs) => {
                    for &input in inputs {
                        feedthrough.by_input.entry(input).or_default().push(output);
                    }
                }
            }
        }
        feedthrough
    }
}

/// The longest path through the graph, counted in edges between components (an edge inside
/// one component counts nothing), by an explicit-stack depth-first search: a system of a
/// hundred thousand components in a chain must not overflow the call stack. A node met again
/// on the current path closes a cycle, returned as Err with its nodes in order.
pub(crate) fn longest_path(edges: &HashMap<Node, Vec<Node>>, starts: &[Node]) -> Result<usize, Vec<Node>> {
    enum Mark {
        OnPath,
        Done(usize),
    }
    let through = |a: Node, b: Node| usize::from(a.0 != b.0);
    let mut marks: HashMap<Node, Mark> = HashMap::new();
    let mut longest = 0;
    for &start in starts {
        if marks.contains_key(&start) {
            continue;
        }
        // Each frame: the node, the next of its edges to follow, the longest path found from it.
        let mut stack: Vec<(Node, usize, usize)> = vec![(start, 0, 0)];
        marks.insert(start, Mark::OnPath);
        while let Some(&(node, next, best)) = stack.last() {
            let out = edges.get(&node).map(Vec::as_slice).unwrap_or(&[]);
            if let Some(&child) = out.get(next) {
                if let Some(top) = stack.last_mut() {
                    top.1 += 1;
                }
                match marks.get(&child) {
                    Some(Mark::OnPath) => {
                        let at = stack.iter().position(|frame| frame.0 == child).unwrap_or(0);
                        let mut cycle: Vec<Node> = stack[at..].iter().map(|frame| frame.0).collect();
                        cycle.push(child);
                        return Err(cycle);
                    }
                    Some(Mark::Done(length)) => {
                        let length = through(node, child) + length;
                        if let Some(top) = stack.last_mut() {
                            top.2 = top.2.max(length);
                        }
                    }
                    None => {
                        marks.insert(child, Mark::OnPath);
                        stack.push((child, 0, 0));
                    }
                }
            } else {
                stack.pop();
                marks.insert(node, Mark::Done(best));
                longest = longest.max(best);
                if let Some(parent) = stack.last_mut() {
                    parent.2 = parent.2.max(through(parent.0, node) + best);
                }
            }
        }
    }
    Ok(longest)
}

/// The dependencies of a system: between components (who drives whom) and between variables
/// (connections, and each FMU's direct feedthrough from its ModelStructure).
pub(crate) struct Graph {
    /// The components each component drives, in declaration order.
    pub(crate) drives: Vec<Vec<usize>>,
    pub(crate) longest_feedthrough_chain: usize,
}

impl Graph {
    pub(crate) fn of(lookup: &Lookup, structure: &SystemStructure) -> Result<Graph, CosimError> {
        let (fmus, names) = (&lookup.fmus, lookup.names);
        let count = names.len();
        let mut drives = vec![Vec::new(); count];
        // Variable nodes (component, position in its description), and their edges.
        let mut edges: HashMap<Node, Vec<Node>> = HashMap::new();
        let mut connected_inputs: Vec<Node> = Vec::new();
        for c in &structure.connections {
            let (Some(&from), Some(&to)) =
                (lookup.index.get(c.start_element.as_str()), lookup.index.get(c.end_element.as_str()))
            else {
                continue;
            };
            drives[from].push(to);
            let (output, input) =
                (fmus[from].description.position(&c.start_connector), fmus[to].description.position(&c.end_connector));
            if let (Some(output), Some(input)) = (output, input) {
                edges.entry((from, output)).or_default().push((to, input));
                connected_inputs.push((to, input));
            }
        }
        for list in &mut drives {
            list.sort_unstable();
            list.dedup();
        }
        // Inside each FMU: a connected input reaches the outputs that depend on it directly,
        // from each FMU's ModelStructure read once into an index by input.
        let mut feedthrough: HashMap<*const Fmu, Feedthrough> = HashMap::new();
        for &(k, input) in &connected_inputs {
            let of_fmu =
                feedthrough.entry(Arc::as_ptr(&fmus[k])).or_insert_with(|| Feedthrough::of(&fmus[k].description));
            let mut reached: Vec<usize> = of_fmu.from_every_input.clone();
            reached.extend(of_fmu.by_input.get(&input).into_iter().flatten());
            reached.sort_unstable();
            edges.entry((k, input)).or_default().extend(reached.into_iter().map(|output| (k, output)));
        }
        let name = |(k, v): Node| format!("{}.{}", names[k], fmus[k].description.variables[v].name);
        let mut starts: Vec<Node> = edges.keys().copied().collect();
        starts.sort_unstable();
        let chain = longest_path(&edges, &starts).map_err(|cycle| {
            let names: Vec<String> = cycle.into_iter().map(name).collect();
            CosimError::Wiring(format!(
                "algebraic loop: {} (each output depends directly on the input before it; a fixed-step master cannot solve it)",
                names.join(" -> ")
            ))
        })?;
        Ok(Graph { drives, longest_feedthrough_chain: chain })
    }

    /// A topological order of the components (sources first); where a feedback loop leaves no
    /// component free, the one declared first among those waiting is taken next, which opens
    /// the loop there. Ties go to the order of declaration.
    pub(crate) fn stepping_order(&self) -> Vec<usize> {
        use std::cmp::Reverse;
        let count = self.drives.len();
        let mut waiting_on = vec![0usize; count];
        for list in &self.drives {
            for &to in list {
                waiting_on[to] += 1;
            }
        }
        // The free components by declaration (a heap of the smallest index), and a cursor over
        // the declaration order for the component that opens a loop.
        let mut free: std::collections::BinaryHeap<Reverse<usize>> =
            (0..count).filter(|&k| waiting_on[k] == 0).map(Reverse).collect();
        let mut done = vec![false; count];
        let mut first_waiting = 0;
        let mut order = Vec::with_capacity(count);
        while order.len() < count {
            let next = loop {
                match free.pop() {
                    Some(Reverse(k)) if !done[k] => break k,
                    Some(_) => continue,
                    None => {
                        while done[first_waiting] {
                            first_waiting += 1;
                        }
                        break first_waiting;
                    }
                }
            };
            done[next] = true;
            order.push(next);
            for &to in &self.drives[next] {
                waiting_on[to] = waiting_on[to].saturating_sub(1);
                if waiting_on[to] == 0 && !done[to] {
                    free.push(Reverse(to));
                }
            }
        }
        order
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_million_node_chain_is_walked_without_recursion_and_a_cycle_is_named() {
        // A chain that crosses a component at every edge: its longest path is its length.
        let n = 1_000_000;
        let edges: HashMap<Node, Vec<Node>> = (0..n).map(|k| ((k, 0), vec![(k + 1, 0)])).collect();
        assert_eq!(longest_path(&edges, &[(0, 0)]), Ok(n));
        // Edges inside one component count nothing.
        let inside: HashMap<Node, Vec<Node>> = HashMap::from([((0, 0), vec![(0, 1)]), ((0, 1), vec![(1, 0)])]);
        assert_eq!(longest_path(&inside, &[(0, 0)]), Ok(1));
        let mut cyclic = edges.clone();
        cyclic.insert((n, 0), vec![(n - 2, 0)]);
        assert_eq!(longest_path(&cyclic, &[(0, 0)]), Err(vec![(n - 2, 0), (n - 1, 0), (n, 0), (n - 2, 0)]));
    }

    /// The documented rule of the stepping order, as plainly as it can be written: the first
    /// free component by declaration, else the first not yet taken.
    fn order_by_the_rule(drives: &[Vec<usize>]) -> Vec<usize> {
        let count = drives.len();
        let mut waiting_on = vec![0usize; count];
        for list in drives {
            for &to in list {
                waiting_on[to] += 1;
            }
        }
        let mut done = vec![false; count];
        let mut order = Vec::new();
        while order.len() < count {
            let next = (0..count)
                .find(|&k| !done[k] && waiting_on[k] == 0)
                .or_else(|| (0..count).find(|&k| !done[k]))
                .unwrap();
            done[next] = true;
            order.push(next);
            for &to in &drives[next] {
                waiting_on[to] = waiting_on[to].saturating_sub(1);
            }
        }
        order
    }

    #[test]
    fn the_stepping_order_follows_its_rule_on_graphs_with_loops() {
        // Pseudo-random graphs (a fixed linear congruential sequence), loops included.
        let mut state: u64 = 12345;
        let mut next = |m: usize| {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (state >> 33) as usize % m
        };
        for _ in 0..200 {
            let count = 1 + next(12);
            let mut drives = vec![Vec::new(); count];
            for _ in 0..next(3 * count + 1) {
                let (from, to) = (next(count), next(count));
                if from != to && !drives[from].contains(&to) {
                    drives[from].push(to);
                }
            }
            for list in &mut drives {
                list.sort_unstable();
            }
            let graph = Graph { drives: drives.clone(), longest_feedthrough_chain: 0 };
            assert_eq!(graph.stepping_order(), order_by_the_rule(&drives), "{drives:?}");
        }
    }
}
