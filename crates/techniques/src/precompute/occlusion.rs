//! Any-hit ("is anything in the way?") ray queries for AO baking: a 4-wide BVH whose leaves hold
//! four triangles, traversed with 4-lane SIMD through glam's `Vec4` (SSE2 on x86-64, NEON on
//! aarch64, scalar elsewhere; no `unsafe` here).
//!
//! `obvhs` builds the hierarchy (PLOC + reinsertion); this module lays it out for the one
//! query AO needs and traverses it. Why not obvhs's own traversal: its CWBVH nodes store 8-bit
//! quantized child boxes whose decoding (48 scalar byte-to-float conversions per node on
//! baseline x86-64) dominated; on the 100k-triangle benchmark sphere, one thread, 64 cosine rays
//! per vertex, it gave 2.3 M rays/s (9.6 nodes and 4.8 triangles per ray). The same rays
//! through [`OcclusionBvh::unoccluded`] give 3.5 M rays/s, and through
//! [`OcclusionBvh::rays_from`], which exploits that AO rays share their origin, 5.8 M rays/s
//! (`cargo bench -p shadeloom-techniques --bench precompute`: 11.5–13.1 M rays/s on two cores).
//! All three answer identically on those rays; the tests compare this module with brute force.

use glam::{Vec3, Vec3A, Vec4};
use obvhs::{BvhBuildParams, bvh2::Bvh2, bvh2::builder::build_bvh2_from_tris, triangle::Triangle};

/// Child reference: a node index, or (with this bit) a leaf `first block | (blocks - 1) << 24`.
const LEAF: u32 = 1 << 31;
const LEAF_BLOCKS_SHIFT: u32 = 24;
const LEAF_FIRST_MASK: u32 = (1 << LEAF_BLOCKS_SHIFT) - 1;
/// Most triangle blocks one leaf reference can name (7 bits of count).
const MAX_LEAF_BLOCKS: usize = 128;
/// Most triangles the 24-bit block index can address.
pub const MAX_TRIANGLES: usize = (LEAF_FIRST_MASK as usize + 1) * 4;

/// Four child boxes in structure-of-arrays form: `bounds[0..3]` = min x/y/z, `bounds[3..6]` =
/// max x/y/z, lane `i` = child `i`. Unused lanes hold an inverted (+inf / -inf) box no ray hits.
#[derive(Clone, Copy, Debug)]
struct Node4 {
    bounds: [Vec4; 6],
    children: [u32; 4],
}

/// Up to four triangles as `v0` and the edges `v1 - v0`, `v2 - v0`, one lane each. Unused lanes
/// have zero edges: their determinant is 0 and they never report a hit.
#[derive(Clone, Copy, Debug)]
struct Tri4 {
    v0: [Vec4; 3],
    e1: [Vec4; 3],
    e2: [Vec4; 3],
}

/// A ray prepared for the 4-wide tests: every component broadcast to all lanes.
struct Ray4 {
    origin: [Vec4; 3],
    dir: [Vec4; 3],
    inv_dir: [Vec4; 3],
    /// For each axis, which `bounds` row is the entry plane (min for positive directions) and
    /// which the exit plane.
    near: [usize; 3],
    far: [usize; 3],
    tmin: Vec4,
    tmax: Vec4,
}

impl Ray4 {
    fn new(origin: Vec3, dir: Vec3, tmin: f32, tmax: f32) -> Self {
        // A zero component would give inf * 0 = NaN in the slab test; a huge finite inverse
        // keeps the arithmetic ordered and still classifies boxes correctly.
        let safe_inv = |d: f32| {
            if d.abs() < 1e-20 {
                1e20f32.copysign(d)
            } else {
                1.0 / d
            }
        };
        let inv = Vec3::new(safe_inv(dir.x), safe_inv(dir.y), safe_inv(dir.z));
        let near = |a: usize| if inv[a] >= 0.0 { a } else { a + 3 };
        Self {
            origin: [origin.x, origin.y, origin.z].map(Vec4::splat),
            dir: [dir.x, dir.y, dir.z].map(Vec4::splat),
            inv_dir: [inv.x, inv.y, inv.z].map(Vec4::splat),
            near: [near(0), near(1), near(2)],
            far: [(near(0) + 3) % 6, (near(1) + 3) % 6, (near(2) + 3) % 6],
            tmin: Vec4::splat(tmin),
            tmax: Vec4::splat(tmax),
        }
    }

    /// Slab test of four boxes, `t(axis, row)` giving the ray parameter where the ray crosses
    /// plane `row` of the boxes along `axis`.
    #[inline(always)]
    fn slab_mask(&self, t: impl Fn(usize, usize) -> Vec4) -> u32 {
        let t_near = t(0, self.near[0])
            .max(t(1, self.near[1]))
            .max(t(2, self.near[2]).max(self.tmin));
        let t_far = t(0, self.far[0])
            .min(t(1, self.far[1]))
            .min(t(2, self.far[2]).min(self.tmax));
        t_near.cmple(t_far).bitmask()
    }
}

impl Node4 {
    const EMPTY: Self = Self {
        bounds: [
            Vec4::INFINITY,
            Vec4::INFINITY,
            Vec4::INFINITY,
            Vec4::NEG_INFINITY,
            Vec4::NEG_INFINITY,
            Vec4::NEG_INFINITY,
        ],
        children: [0; 4],
    };

    /// Bit `i` set when the ray's `[tmin, tmax]` overlaps child box `i`.
    #[inline(always)]
    fn hit_mask(&self, ray: &Ray4) -> u32 {
        ray.slab_mask(|axis, row| (self.bounds[row] - ray.origin[axis]) * ray.inv_dir[axis])
    }

    /// [`Self::hit_mask`] for a node whose bounds were stored relative to the ray origin.
    #[inline(always)]
    fn hit_mask_relative(&self, ray: &Ray4) -> u32 {
        ray.slab_mask(|axis, row| self.bounds[row] * ray.inv_dir[axis])
    }
}

impl Tri4 {
    fn new(tris: &[Triangle]) -> Self {
        debug_assert!(tris.len() <= 4);
        let mut lanes = [[[0.0f32; 4]; 3]; 3];
        for (lane, t) in tris.iter().enumerate() {
            let (e1, e2) = (t.v1 - t.v0, t.v2 - t.v0);
            for axis in 0..3 {
                lanes[0][axis][lane] = t.v0[axis];
                lanes[1][axis][lane] = e1[axis];
                lanes[2][axis][lane] = e2[axis];
            }
        }
        let rows = |r: [[f32; 4]; 3]| r.map(Vec4::from_array);
        Self {
            v0: rows(lanes[0]),
            e1: rows(lanes[1]),
            e2: rows(lanes[2]),
        }
    }

    /// The parts of Möller-Trumbore that depend only on the ray origin.
    #[inline(always)]
    fn seen_from(&self, origin: &[Vec4; 3]) -> TrianglesFrom {
        let [e1x, e1y, e1z] = self.e1;
        let [e2x, e2y, e2z] = self.e2;
        let s = [
            origin[0] - self.v0[0],
            origin[1] - self.v0[1],
            origin[2] - self.v0[2],
        ];
        let [sx, sy, sz] = s;
        let q = [
            sy * e1z - sz * e1y,
            sz * e1x - sx * e1z,
            sx * e1y - sy * e1x,
        ];
        TrianglesFrom {
            e1: self.e1,
            e2: self.e2,
            s,
            q,
            t_numerator: e2x * q[0] + e2y * q[1] + e2z * q[2],
        }
    }

    /// Möller-Trumbore on four triangles; both faces count.
    #[inline(always)]
    fn any_hit(&self, ray: &Ray4) -> bool {
        self.seen_from(&ray.origin).any_hit(ray)
    }
}

/// A [`Tri4`] seen from one origin: `s = origin - v0`, `q = s x e1` and `e2 . q` computed once
/// for all rays from there. The per-ray part is the same arithmetic as for a [`Tri4`], so both
/// give bit-identical answers.
#[derive(Clone, Copy, Debug)]
struct TrianglesFrom {
    e1: [Vec4; 3],
    e2: [Vec4; 3],
    s: [Vec4; 3],
    q: [Vec4; 3],
    t_numerator: Vec4,
}

impl TrianglesFrom {
    #[inline(always)]
    fn any_hit(&self, ray: &Ray4) -> bool {
        let [dx, dy, dz] = ray.dir;
        let [e1x, e1y, e1z] = self.e1;
        let [e2x, e2y, e2z] = self.e2;
        let [sx, sy, sz] = self.s;
        let [qx, qy, qz] = self.q;
        let (px, py, pz) = (
            dy * e2z - dz * e2y,
            dz * e2x - dx * e2z,
            dx * e2y - dy * e2x,
        );
        let inv_det = Vec4::ONE / (e1x * px + e1y * py + e1z * pz);
        let u = (sx * px + sy * py + sz * pz) * inv_det;
        let v = (dx * qx + dy * qy + dz * qz) * inv_det;
        let t = self.t_numerator * inv_det;
        // A zero determinant makes u and v infinite or NaN, which every comparison below rejects.
        let inside = u.cmpge(Vec4::ZERO) & v.cmpge(Vec4::ZERO) & (u + v).cmple(Vec4::ONE);
        (inside & t.cmpge(ray.tmin) & t.cmple(ray.tmax)).any()
    }
}

/// Errors building the occlusion structure.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum OcclusionError {
    #[error("{count} triangles exceed the occlusion BVH's limit of {MAX_TRIANGLES}")]
    TooManyTriangles { count: usize },
}

/// Triangles in a 4-wide BVH, answering "does this ray hit anything within `[tmin, tmax]`?".
#[derive(Clone, Debug)]
pub struct OcclusionBvh {
    nodes: Vec<Node4>,
    blocks: Vec<Tri4>,
    /// Child reference of the root: a node, a leaf, or `None` for no triangles.
    root: Option<u32>,
    /// Longest root-to-leaf path, in nodes; bounds the traversal stack.
    depth: usize,
}

impl OcclusionBvh {
    /// Builds over all triangles (degenerate ones included: they never report a hit).
    pub fn new(tris: &[Triangle]) -> Result<Self, OcclusionError> {
        if tris.len() > MAX_TRIANGLES {
            return Err(OcclusionError::TooManyTriangles { count: tris.len() });
        }
        let mut out = Self {
            nodes: Vec::new(),
            blocks: Vec::new(),
            root: None,
            depth: 0,
        };
        if tris.is_empty() {
            return Ok(out);
        }
        // One triangle per binary leaf: leaf sizes are chosen here, where four cost one test.
        let params = BvhBuildParams {
            max_prims_per_leaf: 1,
            ..BvhBuildParams::medium_build()
        };
        let bvh2 = build_bvh2_from_tris(tris, params, &mut Default::default());
        Collapse::new(&bvh2, tris).run(&mut out);
        Ok(out)
    }

    /// True when the segment `origin + t * dir`, `t` in `[tmin, tmax]`, hits no triangle.
    /// `dir` need not be unit length (`t` is then in units of `dir`). For many rays from one
    /// point, [`Self::rays_from`] is faster.
    pub fn unoccluded(&self, origin: Vec3, dir: Vec3, tmin: f32, tmax: f32) -> bool {
        let Some(root) = self.root else {
            return true;
        };
        let mut stack = Stack::with_capacity(self.stack_capacity());
        stack.push_lanes(&[root; 4], 1);
        !self.any_hit_below(&Ray4::new(origin, dir, tmin, tmax), &mut stack)
    }

    /// Prepares rays that all start at `origin` (AO casts dozens per point). Every box that
    /// contains `origin` is entered by every such ray, so those boxes are found once here and
    /// skipped per ray; each ray then only tests the boxes hanging off that set — independent
    /// tests instead of a root-to-leaf chain of dependent ones — and descends where it hits.
    /// Gives the same answers as [`Self::unoccluded`] with `tmin = 0`. Reuse the result for
    /// the next point with [`RaysFrom::set_origin`] (no allocation then).
    pub fn rays_from(&self, origin: Vec3) -> RaysFrom<'_> {
        let mut rays = RaysFrom {
            bvh: self,
            origin,
            near: Vec::new(),
            frontier: Vec::new(),
            stack: Stack::with_capacity(0),
            inside: Vec::new(),
        };
        rays.set_origin(origin);
        rays
    }

    fn leaf_blocks(&self, leaf: u32) -> &[Tri4] {
        let first = (leaf & LEAF_FIRST_MASK) as usize;
        let count = (((leaf & !LEAF) >> LEAF_BLOCKS_SHIFT) + 1) as usize;
        &self.blocks[first..first + count]
    }

    fn leaf_hit(&self, leaf: u32, ray: &Ray4) -> bool {
        self.leaf_blocks(leaf).iter().any(|b| b.any_hit(ray))
    }

    /// Depth-first any-hit search of the subtrees whose references are on `stack`.
    fn any_hit_below(&self, ray: &Ray4, stack: &mut Stack) -> bool {
        while let Some(current) = stack.pop() {
            if current & LEAF != 0 {
                if self.leaf_hit(current, ray) {
                    return true;
                }
            } else {
                let node = &self.nodes[current as usize];
                stack.push_lanes(&node.children, node.hit_mask(ray));
            }
        }
        false
    }

    /// Most entries a traversal from the root pushes: at most three more per level.
    fn stack_capacity(&self) -> usize {
        3 * self.depth + 1
    }
}

/// Traversal stack with room for a whole node's children past its capacity, so pushes need no
/// branch per child: every lane is written and the length advances by the lane's hit bit
/// (hit masks are data-dependent and mispredict as branches).
struct Stack {
    items: Vec<u32>,
    len: usize,
}

impl Stack {
    fn with_capacity(capacity: usize) -> Self {
        Self {
            items: vec![0; capacity + 4],
            len: 0,
        }
    }

    fn clear(&mut self) {
        self.len = 0;
    }

    fn capacity(&self) -> usize {
        self.items.len() - 4
    }

    #[inline(always)]
    fn push_lanes(&mut self, children: &[u32; 4], mask: u32) {
        for (lane, &child) in children.iter().enumerate() {
            self.items[self.len] = child;
            self.len += ((mask >> lane) & 1) as usize;
        }
    }

    #[inline(always)]
    fn pop(&mut self) -> Option<u32> {
        self.len = self.len.checked_sub(1)?;
        Some(self.items[self.len])
    }
}

/// Rays from one origin, see [`OcclusionBvh::rays_from`].
pub struct RaysFrom<'a> {
    bvh: &'a OcclusionBvh,
    origin: Vec3,
    /// Triangles of the leaves whose box contains the origin: every ray tests them.
    near: Vec<TrianglesFrom>,
    /// The children of boxes containing the origin that do not contain it themselves, packed
    /// four to a node with bounds relative to the origin.
    frontier: Vec<Node4>,
    stack: Stack,
    /// Scratch for [`Self::set_origin`]'s walk over the boxes containing the origin.
    inside: Vec<u32>,
}

impl RaysFrom<'_> {
    /// Re-targets these rays to start at `origin`, reusing the buffers.
    pub fn set_origin(&mut self, origin: Vec3) {
        let bvh = self.bvh;
        self.origin = origin;
        self.near.clear();
        self.frontier.clear();
        match bvh.root {
            None => {}
            Some(root) if root & LEAF != 0 => self.add_near_leaf(root),
            // The root's own box is not stored; its children are tested like any other's.
            Some(root) => {
                self.inside.clear();
                self.inside.push(root);
                let mut packed = 0;
                while let Some(n) = self.inside.pop() {
                    let node = &bvh.nodes[n as usize];
                    for lane in 0..4 {
                        let row = |r: usize| {
                            Vec3::new(
                                node.bounds[r][lane],
                                node.bounds[r + 1][lane],
                                node.bounds[r + 2][lane],
                            )
                        };
                        let (lo, hi) = (row(0), row(3));
                        if lo.x > hi.x {
                            continue; // unused lane
                        }
                        let child = node.children[lane];
                        if origin.cmpge(lo).all() && origin.cmple(hi).all() {
                            if child & LEAF != 0 {
                                self.add_near_leaf(child);
                            } else {
                                self.inside.push(child);
                            }
                            continue;
                        }
                        if packed % 4 == 0 {
                            self.frontier.push(Node4::EMPTY);
                        }
                        let slot = self.frontier.last_mut().expect("pushed above");
                        let (lo, hi) = (lo - origin, hi - origin);
                        for axis in 0..3 {
                            slot.bounds[axis][packed % 4] = lo[axis];
                            slot.bounds[axis + 3][packed % 4] = hi[axis];
                        }
                        slot.children[packed % 4] = child;
                        packed += 1;
                    }
                }
            }
        }
        let capacity = 4 * self.frontier.len() + bvh.stack_capacity();
        if self.stack.capacity() < capacity {
            self.stack = Stack::with_capacity(capacity);
        }
    }

    fn add_near_leaf(&mut self, leaf: u32) {
        let origin = [self.origin.x, self.origin.y, self.origin.z].map(Vec4::splat);
        let blocks = self.bvh.leaf_blocks(leaf);
        self.near
            .extend(blocks.iter().map(|b| b.seen_from(&origin)));
    }

    /// True when `origin + t * dir`, `t` in `[0, tmax]`, hits no triangle.
    pub fn unoccluded(&mut self, dir: Vec3, tmax: f32) -> bool {
        let bvh = self.bvh;
        let ray = Ray4::new(self.origin, dir, 0.0, tmax);
        if self.near.iter().any(|tris| tris.any_hit(&ray)) {
            return false;
        }
        self.stack.clear();
        for node in &self.frontier {
            self.stack
                .push_lanes(&node.children, node.hit_mask_relative(&ray));
        }
        !bvh.any_hit_below(&ray, &mut self.stack)
    }
}

/// Turns obvhs's binary hierarchy into [`Node4`]s: each 4-wide node takes the binary node's two
/// children and keeps opening the largest-area one until it has four; a subtree of at most four
/// triangles becomes one [`Tri4`] leaf.
struct Collapse<'a> {
    bvh2: &'a Bvh2,
    tris: &'a [Triangle],
    /// Triangles under each binary node.
    counts: Vec<u32>,
}

impl<'a> Collapse<'a> {
    fn new(bvh2: &'a Bvh2, tris: &'a [Triangle]) -> Self {
        // Parents before children in `order`, so the reverse pass sums children first.
        let nodes = &bvh2.nodes;
        let mut order = Vec::with_capacity(nodes.len());
        let mut stack = vec![0usize];
        while let Some(n) = stack.pop() {
            order.push(n);
            if nodes[n].prim_count == 0 {
                let c = nodes[n].first_index as usize;
                stack.extend([c, c + 1]);
            }
        }
        let mut counts = vec![0u32; nodes.len()];
        for &n in order.iter().rev() {
            counts[n] = match nodes[n].prim_count {
                0 => {
                    let c = nodes[n].first_index as usize;
                    counts[c] + counts[c + 1]
                }
                k => k,
            };
        }
        Self { bvh2, tris, counts }
    }

    fn is_leaf_sized(&self, n: usize) -> bool {
        self.bvh2.nodes[n].prim_count != 0 || self.counts[n] <= 4
    }

    fn run(&self, out: &mut OcclusionBvh) {
        if self.is_leaf_sized(0) {
            out.root = Some(self.leaf(0, out));
            out.depth = 0;
            return;
        }
        out.root = Some(0);
        out.nodes.push(Node4::EMPTY);
        // (binary node, 4-wide node it fills, depth of that node)
        let mut work = vec![(0usize, 0usize, 1usize)];
        while let Some((n, slot, depth)) = work.pop() {
            out.depth = out.depth.max(depth);
            let mut node = Node4::EMPTY;
            for (lane, child) in self.widen(n).into_iter().enumerate() {
                let aabb = self.bvh2.nodes[child].aabb;
                // Inflate by a few ulps of the coordinates so rounding in the slab test never
                // culls a box that a ray touches exactly at its surface.
                let pad = Vec3A::splat(aabb.min.abs().max(aabb.max.abs()).max_element() * 4e-7);
                let (lo, hi) = (aabb.min - pad, aabb.max + pad);
                for axis in 0..3 {
                    node.bounds[axis][lane] = lo[axis];
                    node.bounds[axis + 3][lane] = hi[axis];
                }
                node.children[lane] = if self.is_leaf_sized(child) {
                    self.leaf(child, out)
                } else {
                    out.nodes.push(Node4::EMPTY);
                    let index = out.nodes.len() - 1;
                    work.push((child, index, depth + 1));
                    index as u32
                };
            }
            out.nodes[slot] = node;
        }
    }

    /// Up to four binary descendants of inner node `n` that together cover its subtree.
    fn widen(&self, n: usize) -> Vec<usize> {
        let nodes = &self.bvh2.nodes;
        let first = nodes[n].first_index as usize;
        let mut set = vec![first, first + 1];
        while set.len() < 4 {
            let widest = set
                .iter()
                .enumerate()
                .filter(|&(_, &c)| !self.is_leaf_sized(c))
                .max_by(|a, b| {
                    let area = |c: usize| nodes[c].aabb.half_area();
                    area(*a.1).total_cmp(&area(*b.1))
                })
                .map(|(i, _)| i);
            let Some(i) = widest else { break };
            let c = nodes[set[i]].first_index as usize;
            set[i] = c;
            set.push(c + 1);
        }
        set
    }

    /// Packs every triangle under binary node `n` into consecutive [`Tri4`] blocks.
    fn leaf(&self, n: usize, out: &mut OcclusionBvh) -> u32 {
        let nodes = &self.bvh2.nodes;
        let mut tris = Vec::new();
        let mut stack = vec![n];
        while let Some(m) = stack.pop() {
            let node = &nodes[m];
            if node.prim_count == 0 {
                let c = node.first_index as usize;
                stack.extend([c, c + 1]);
            } else {
                let slots =
                    node.first_index as usize..(node.first_index + node.prim_count) as usize;
                tris.extend(slots.map(|s| self.tris[self.bvh2.primitive_indices[s] as usize]));
            }
        }
        let first = out.blocks.len();
        out.blocks.extend(tris.chunks(4).map(Tri4::new));
        let blocks = out.blocks.len() - first;
        // obvhs caps binary leaves at 255 triangles and `new` checked the total count.
        debug_assert!((1..=MAX_LEAF_BLOCKS).contains(&blocks));
        LEAF | ((blocks as u32 - 1) << LEAF_BLOCKS_SHIFT) | first as u32
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::precompute::sampling::SplitMix64;

    fn tri(a: Vec3, b: Vec3, c: Vec3) -> Triangle {
        Triangle {
            v0: a.into(),
            v1: b.into(),
            v2: c.into(),
        }
    }

    fn random_point(rng: &mut SplitMix64, scale: f32) -> Vec3 {
        Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32()) * 2.0 * scale - scale
    }

    /// The same triangle test on every block, no hierarchy: what the BVH must agree with.
    fn brute_force_unoccluded(tris: &[Triangle], origin: Vec3, dir: Vec3, tmax: f32) -> bool {
        let ray = Ray4::new(origin, dir, 0.0, tmax);
        !tris.chunks(4).map(Tri4::new).any(|b| b.any_hit(&ray))
    }

    fn soup(rng: &mut SplitMix64) -> Vec<Triangle> {
        let mut tris: Vec<Triangle> = (0..3000)
            .map(|_| {
                let c = random_point(rng, 10.0);
                tri(
                    c + random_point(rng, 0.6),
                    c + random_point(rng, 0.6),
                    c + random_point(rng, 0.6),
                )
            })
            .collect();
        // Degenerate ones: a point and a line.
        tris.push(tri(Vec3::ONE, Vec3::ONE, Vec3::ONE));
        tris.push(tri(Vec3::ZERO, Vec3::X, Vec3::X * 2.0));
        tris
    }

    /// A direction, every fifth one along an axis and every fifth with a zero component (they
    /// exercise the zero-component inverse).
    fn random_dir(rng: &mut SplitMix64, i: usize) -> Vec3 {
        let dir = random_point(rng, 1.0);
        match i % 5 {
            0 => Vec3::X * dir.x.signum(),
            1 => Vec3::new(dir.x, 0.0, dir.z),
            _ => dir,
        }
    }

    #[test]
    fn traversal_agrees_with_brute_force_on_a_random_soup() {
        let mut rng = SplitMix64::new(7);
        let tris = soup(&mut rng);
        let bvh = OcclusionBvh::new(&tris).expect("bvh");
        let (mut open, mut blocked) = (0, 0);
        for i in 0..10_000 {
            let origin = random_point(&mut rng, 12.0);
            let dir = random_dir(&mut rng, i);
            let tmax = if i % 3 == 0 { 4.0 } else { f32::INFINITY };
            let expected = brute_force_unoccluded(&tris, origin, dir, tmax);
            assert_eq!(
                bvh.unoccluded(origin, dir, 0.0, tmax),
                expected,
                "ray {i}: {origin} + t {dir}, tmax {tmax}"
            );
            if expected { open += 1 } else { blocked += 1 }
        }
        // Both outcomes well represented, or the comparison proves little.
        assert!(
            open > 1500 && blocked > 1500,
            "open {open}, blocked {blocked}"
        );
    }

    /// The shared-origin path skips the boxes containing the origin and tests the near
    /// triangles with precomputed terms: it must give exactly the brute-force answers, above
    /// all for origins sitting on a surface (where those boxes and triangles are the ones hit).
    #[test]
    fn rays_from_one_origin_agree_with_brute_force() {
        let mut rng = SplitMix64::new(11);
        let tris = soup(&mut rng);
        let bvh = OcclusionBvh::new(&tris).expect("bvh");
        let mut rays = bvh.rays_from(Vec3::ZERO);
        let (mut open, mut blocked, mut near_blocked) = (0, 0, 0);
        for point in 0..400 {
            let origin = if point % 2 == 0 {
                random_point(&mut rng, 12.0)
            } else {
                // Just above a random triangle.
                let t = &tris[(rng.next_u64() % 3000) as usize];
                let (a, b) = (rng.next_f32() * 0.5, rng.next_f32() * 0.5);
                let n = (t.v1 - t.v0).cross(t.v2 - t.v0).normalize();
                Vec3::from(t.v0 + (t.v1 - t.v0) * a + (t.v2 - t.v0) * b + n * 1e-4)
            };
            rays.set_origin(origin);
            for i in 0..25 {
                let dir = random_dir(&mut rng, i);
                let tmax = if i % 3 == 0 { 0.5 } else { f32::INFINITY };
                let expected = brute_force_unoccluded(&tris, origin, dir, tmax);
                assert_eq!(
                    rays.unoccluded(dir, tmax),
                    expected,
                    "point {point} ray {i}: {origin} + t {dir}, tmax {tmax}"
                );
                if expected {
                    open += 1;
                } else {
                    blocked += 1;
                    near_blocked += (point % 2) as u32 * (tmax < 1.0) as u32;
                }
            }
        }
        assert!(
            open > 1500 && blocked > 1500 && near_blocked > 200,
            "open {open}, blocked {blocked}, blocked within 0.5 of a surface {near_blocked}"
        );
    }

    #[test]
    fn single_triangle_both_faces_and_segment_limits() {
        let bvh = OcclusionBvh::new(&[tri(Vec3::ZERO, Vec3::X, Vec3::Y)]).expect("bvh");
        let p = Vec3::new(0.25, 0.25, 1.0);
        assert!(!bvh.unoccluded(p, -Vec3::Z, 0.0, f32::INFINITY));
        let below = Vec3::new(0.25, 0.25, -1.0);
        assert!(
            !bvh.unoccluded(below, Vec3::Z, 0.0, f32::INFINITY),
            "back face counts"
        );
        assert!(bvh.unoccluded(p, -Vec3::Z, 0.0, 0.5), "hit beyond tmax");
        assert!(
            bvh.unoccluded(p, Vec3::Z, 0.0, f32::INFINITY),
            "pointing away"
        );
        assert!(bvh.unoccluded(Vec3::new(0.75, 0.75, 1.0), -Vec3::Z, 0.0, f32::INFINITY));
    }

    #[test]
    fn no_triangles_occlude_nothing() {
        let bvh = OcclusionBvh::new(&[]).expect("empty");
        assert!(bvh.unoccluded(Vec3::ZERO, Vec3::X, 0.0, f32::INFINITY));
    }
}
