//! The open list's entry shared by the A* searches (the visibility graph's and the grid's).

use std::cmp::Ordering;

/// An entry of an A* open list kept in a [`std::collections::BinaryHeap`] (a max-heap): the
/// smallest `f` pops first, ties going to the smaller `node`, so that a search never depends on
/// the heap's layout. `extra` (the grid search's g, say) rides along and takes no part in the
/// order.
///
/// ```
/// use ppide_search::OpenEntry;
/// use std::collections::BinaryHeap;
///
/// let mut open = BinaryHeap::new();
/// open.push(OpenEntry { f: 2.0, node: 0, extra: () });
/// open.push(OpenEntry { f: 1.0, node: 7, extra: () });
/// open.push(OpenEntry { f: 1.0, node: 3, extra: () });
/// let order: Vec<usize> = std::iter::from_fn(|| open.pop()).map(|e| e.node).collect();
/// assert_eq!(order, [3, 7, 0]);
/// ```
#[derive(Debug, Clone, Copy)]
pub struct OpenEntry<T = ()> {
    /// g + h: the length of the best path through the node found so far, estimated.
    pub f: f64,
    /// The node.
    pub node: usize,
    /// Carried along, not compared.
    pub extra: T,
}

impl<T> PartialEq for OpenEntry<T> {
    fn eq(&self, o: &Self) -> bool {
        self.cmp(o) == Ordering::Equal
    }
}

impl<T> Eq for OpenEntry<T> {}

impl<T> Ord for OpenEntry<T> {
    fn cmp(&self, o: &Self) -> Ordering {
        o.f.total_cmp(&self.f).then_with(|| o.node.cmp(&self.node))
    }
}

impl<T> PartialOrd for OpenEntry<T> {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}
