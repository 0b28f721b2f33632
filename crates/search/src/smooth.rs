//! The shortcut pass: drop a vertex whenever its neighbours reach each other.

use ppide_geometry::{DVec2, World};

/// Removes vertices greedily while the path stays valid: the new leg must pass reach and the
/// turns at both of its ends must stay within one free wedge. A valid path stays valid.
pub fn shortcut(world: &World, mut path: Vec<DVec2>) -> Vec<DVec2> {
    let turn_ok = |path: &[DVec2], i: usize| -> bool {
        i == 0 || i + 1 >= path.len() || world.turn_is_free(path[i - 1], path[i], path[i + 1])
    };
    let mut changed = true;
    while changed {
        changed = false;
        let mut i = 1;
        while i + 1 < path.len() {
            if world.reach(path[i - 1], path[i + 1]) {
                let removed = path.remove(i);
                if turn_ok(&path, i - 1) && turn_ok(&path, i) {
                    changed = true;
                    continue;
                }
                path.insert(i, removed);
            }
            i += 1;
        }
    }
    path
}
