//! A bounding volume hierarchy over the faces of one mesh, so a ray tests
//! a few faces instead of all of them (a 20,000-face mesh would otherwise
//! cost 20,000 tests per sample). Built once per mesh by median splits
//! along the longest axis of the face centroids; leaves hold up to 4 faces.

#[derive(Clone, Debug)]
struct Node {
    lo: [f64; 3],
    hi: [f64; 3],
    /// Leaf: faces `order[first..first + count]`; inner: children at
    /// `first` and `first + 1` (count 0).
    first: usize,
    count: usize,
}

#[derive(Clone, Debug, Default)]
pub struct Bvh {
    nodes: Vec<Node>,
    /// Face indices in leaf order.
    order: Vec<usize>,
}

const LEAF: usize = 4;

impl Bvh {
    /// The hierarchy over faces with these bounds (lo, hi).
    pub fn build(bounds: &[([f64; 3], [f64; 3])]) -> Bvh {
        let mut bvh = Bvh {
            nodes: Vec::new(),
            order: (0..bounds.len()).collect(),
        };
        if !bounds.is_empty() {
            bvh.nodes.push(Node {
                lo: [0.0; 3],
                hi: [0.0; 3],
                first: 0,
                count: 0,
            });
            bvh.split(0, 0, bounds.len(), bounds);
        }
        bvh
    }

    fn split(&mut self, node: usize, start: usize, end: usize, bounds: &[([f64; 3], [f64; 3])]) {
        let faces = &mut self.order[start..end];
        let mut lo = [f64::INFINITY; 3];
        let mut hi = [f64::NEG_INFINITY; 3];
        for &f in faces.iter() {
            for c in 0..3 {
                lo[c] = lo[c].min(bounds[f].0[c]);
                hi[c] = hi[c].max(bounds[f].1[c]);
            }
        }
        self.nodes[node].lo = lo;
        self.nodes[node].hi = hi;
        if faces.len() <= LEAF {
            self.nodes[node].first = start;
            self.nodes[node].count = faces.len();
            return;
        }
        let centre = |f: usize, c: usize| bounds[f].0[c] + bounds[f].1[c];
        let axis = (0..3)
            .max_by(|&a, &b| (hi[a] - lo[a]).total_cmp(&(hi[b] - lo[b])))
            .unwrap_or(0);
        let mid = faces.len() / 2;
        faces.select_nth_unstable_by(mid, |&a, &b| centre(a, axis).total_cmp(&centre(b, axis)));
        let left = self.nodes.len();
        for _ in 0..2 {
            self.nodes.push(Node {
                lo,
                hi,
                first: 0,
                count: 0,
            });
        }
        self.nodes[node].first = left;
        self.split(left, start, start + mid, bounds);
        self.split(left + 1, start + mid, end, bounds);
    }

    /// The nearest hit of the ray `o + t d` with `t` in (tmin, tmax):
    /// `hit(face, tmax)` intersects one face and returns its t.
    pub fn closest<H: Copy>(
        &self,
        o: [f64; 3],
        d: [f64; 3],
        tmin: f64,
        mut tmax: f64,
        mut hit: impl FnMut(usize, f64) -> Option<(f64, H)>,
    ) -> Option<(f64, H)> {
        if self.nodes.is_empty() {
            return None;
        }
        let inv = d.map(|x| 1.0 / x);
        let mut best = None;
        // Median splits keep the depth under log2(faces) + 1, so a fixed
        // stack serves every ray without allocating.
        let mut stack = [0usize; 130];
        let mut top = 1;
        while top > 0 {
            top -= 1;
            let node = &self.nodes[stack[top]];
            if !slab(node, o, inv, tmin, tmax) {
                continue;
            }
            if node.count > 0 {
                for &f in &self.order[node.first..node.first + node.count] {
                    if let Some((t, h)) = hit(f, tmax) {
                        if t > tmin && t < tmax {
                            tmax = t;
                            best = Some((t, h));
                        }
                    }
                }
            } else {
                stack[top] = node.first;
                stack[top + 1] = node.first + 1;
                top += 2;
            }
        }
        best
    }
}

/// A node of a hierarchy in depth-first order with threaded links
/// ([`Bvh::threaded`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Threaded {
    /// A box: a ray that misses it goes on at node `skip`, past the
    /// subtree; one that meets it goes on at the next node.
    Box {
        lo: [f64; 3],
        hi: [f64; 3],
        skip: usize,
    },
    /// Face `index` of the faces the hierarchy was built over.
    Face(usize),
}

impl Bvh {
    /// The hierarchy in depth-first order, each box followed by its
    /// subtree (a leaf's faces, or its two children) and linked to the
    /// node after it: a traversal that needs no stack and only moves
    /// forward (`ir::rays`' layout).
    pub fn threaded(&self) -> Vec<Threaded> {
        let mut out = Vec::with_capacity(self.nodes.len() + self.order.len());
        if !self.nodes.is_empty() {
            self.thread(0, &mut out);
        }
        out
    }

    fn thread(&self, node: usize, out: &mut Vec<Threaded>) {
        let at = out.len();
        let n = &self.nodes[node];
        out.push(Threaded::Box {
            lo: n.lo,
            hi: n.hi,
            skip: 0,
        });
        if n.count > 0 {
            out.extend(
                self.order[n.first..n.first + n.count]
                    .iter()
                    .map(|&f| Threaded::Face(f)),
            );
        } else {
            self.thread(n.first, out);
            self.thread(n.first + 1, out);
        }
        let end = out.len();
        if let Threaded::Box { skip, .. } = &mut out[at] {
            *skip = end;
        }
    }
}

/// Whether the ray meets the node's box within (tmin, tmax).
fn slab(node: &Node, o: [f64; 3], inv: [f64; 3], tmin: f64, tmax: f64) -> bool {
    let (mut t0, mut t1) = (tmin, tmax);
    for c in 0..3 {
        let (a, b) = ((node.lo[c] - o[c]) * inv[c], (node.hi[c] - o[c]) * inv[c]);
        let (near, far) = if a <= b { (a, b) } else { (b, a) };
        // NaN (a zero direction on a flat box's plane) keeps the bounds.
        if near > t0 {
            t0 = near;
        }
        if far < t1 {
            t1 = far;
        }
        // A little slack for faces lying in a box's plane.
        if t0 > t1 * (1.0 + 1e-12) + 1e-12 {
            return false;
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The hierarchy finds the same nearest face as testing every face.
    #[test]
    fn finds_the_nearest_face_like_a_linear_scan() {
        // Unit squares on planes z = k, scattered in x and y.
        let faces: Vec<([f64; 3], [f64; 3])> = (0..500)
            .map(|i| {
                let (x, y, z) = (
                    (i * 37 % 23) as f64,
                    (i * 11 % 17) as f64,
                    (i % 29) as f64 + 1.0,
                );
                ([x, y, z], [x + 1.0, y + 1.0, z])
            })
            .collect();
        let bvh = Bvh::build(&faces);
        let hit = |f: usize, o: [f64; 3], d: [f64; 3]| {
            let (lo, hi) = faces[f];
            let t = (lo[2] - o[2]) / d[2];
            let p = [o[0] + d[0] * t, o[1] + d[1] * t];
            (p[0] >= lo[0] && p[0] <= hi[0] && p[1] >= lo[1] && p[1] <= hi[1]).then_some((t, f))
        };
        for k in 0..200 {
            let o = [(k % 20) as f64 + 0.3, (k / 20) as f64 * 1.7 + 0.1, -1.0];
            let d = [0.01 * (k % 7) as f64, -0.02 * (k % 5) as f64, 1.0];
            let linear = (0..faces.len())
                .filter_map(|f| hit(f, o, d))
                .min_by(|a, b| a.0.total_cmp(&b.0));
            let fast = bvh.closest(o, d, 0.0, f64::INFINITY, |f, _| hit(f, o, d));
            assert_eq!(linear.map(|h| h.0), fast.map(|h| h.0), "ray {k}");
        }
    }
}
