//! A joint-space tree with linear nearest-neighbour search.

/// Nodes with parent links; node 0 is the root.
#[derive(Debug, Clone)]
pub struct Tree {
    nodes: Vec<Vec<f64>>,
    parents: Vec<usize>,
}

/// Euclidean joint-space distance.
pub fn distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y) * (x - y))
        .sum::<f64>()
        .sqrt()
}

impl Tree {
    /// A tree holding only `root`.
    pub fn new(root: Vec<f64>) -> Self {
        Tree {
            nodes: vec![root],
            parents: vec![0],
        }
    }

    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// Never empty (there is always the root).
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Node `i`.
    pub fn node(&self, i: usize) -> &[f64] {
        &self.nodes[i]
    }

    /// Add `q` as a child of `parent`; its index.
    pub fn push(&mut self, q: Vec<f64>, parent: usize) -> usize {
        self.nodes.push(q);
        self.parents.push(parent);
        self.nodes.len() - 1
    }

    /// Index of the node nearest `q` (first one on ties: deterministic).
    pub fn nearest(&self, q: &[f64]) -> usize {
        let mut best = (0, f64::INFINITY);
        for (i, n) in self.nodes.iter().enumerate() {
            let d = distance(n, q);
            if d < best.1 {
                best = (i, d);
            }
        }
        best.0
    }

    /// Configurations from the root to node `i`.
    pub fn path_to(&self, mut i: usize) -> Vec<Vec<f64>> {
        let mut out = vec![self.nodes[i].clone()];
        while i != 0 {
            i = self.parents[i];
            out.push(self.nodes[i].clone());
        }
        out.reverse();
        out
    }
}
