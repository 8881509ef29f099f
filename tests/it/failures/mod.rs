//! The failure studies of issue 7, one file per way a method breaks down: each asserts the
//! failure where the paper puts it, and its absence in the paper's method. The studies run on
//! crops that keep the physics in question (each file says what is cut and why that is safe).
//!
//! - `cameras`: the centre camera's clipping nearer than d_min (eq. 10, Fig. 11);
//! - `aliasing`: summing a point outside its diffraction cone (sec. 7.4, Fig. 17);
//! - `fresnel`: the Fresnel (paraxial) distance off axis;
//! - `precision`: a phase computed in f32;
//! - `angular_sampling`: the elemental images' sampling grid seen on a plane (sec. 7.6,
//!   Fig. 15);
//! - `occlusion`: the hogel size against occlusion (eq. 16, sec. 5.1).

mod aliasing;
mod angular_sampling;
mod cameras;
mod fresnel;
mod occlusion;
mod precision;
