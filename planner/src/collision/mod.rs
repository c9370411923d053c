//! Collision checking with parry3d-f64: static scene bodies, robot link shapes,
//! self-collision between non-adjacent links, a clearance margin, and dense motion
//! checks between configurations.
//!
//! Public types use nalgebra (the workspace's math library); [`convert`] is the one
//! place that meets parry's glam-based types.
//!
//! - [`convert`]: nalgebra <-> parry poses and vectors
//! - [`obj`]: a tiny OBJ reader (`v`/`f` lines)
//! - [`shape`]: primitive and convex-hull shapes, thickness bounds
//! - [`world`]: the world and the single-configuration check
//! - [`motion`]: the motion check between two configurations, displacement bounds
//! - [`urdf`]: robot link shapes from URDF collision geometry

pub mod convert;
pub mod motion;
pub mod obj;
pub mod shape;
pub mod urdf;
pub mod world;

pub use motion::{displacement_bound, MotionError, MotionReport};
pub use obj::{parse_obj, read_obj, ObjError, ObjMesh};
pub use shape::{Shape, ShapeError};
pub use urdf::{link_collision_shapes, shape_from_urdf, urdf_origin};
pub use world::{
    ClosestPair, CollisionError, CollisionReport, CollisionWorld, LinkShape, StaticBody,
};
