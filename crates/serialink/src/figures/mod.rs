//! Figures (plotters): curves over time or iterations ([`chart`]), planar arm postures drawn
//! to scale with their iterate trails ([`arm`]), and animations of an arm's motion (a GIF,
//! [`animation_gif`], or a self-playing SVG, [`animation_svg`]); and the figures of the
//! commands and the demo built from robots, IK iterates and trajectories on top of them
//! ([`scenes`]).
//!
//! A chart or arm figure is drawn once, generically over the plotters backend, and rendered
//! in the [`Format`] its file asks for ([`render`]). Every function returns the file's bytes;
//! the caller writes them with [`write_figure`] (so write errors name the file). Legends are
//! serialink's own ([`legend`]): each sample is drawn like its curve, and the box goes into a
//! corner without data, or outside the plotting area when every corner has some.
//!
//! Imports go one way: [`style`] at the bottom; [`legend`] and [`raster`] on it; [`render`]
//! and [`layout`] on those; the figure kinds ([`chart`], [`arm`], [`gif`], [`animation`]) on
//! those; [`scenes`] on the figure kinds.

mod animation;
mod arm;
mod chart;
mod gif;
mod layout;
mod legend;
mod raster;
mod render;
mod scenes;
mod style;
#[cfg(test)]
mod testkit;

pub use animation::animation_svg;
pub use arm::arm;
pub use chart::{Panel, Series, chart};
pub use gif::animation_gif;
pub use legend::Marker;
pub use scenes::{
    TargetMark, error_text, ik_figure, ik_trajectory_csv, sweep, trajectory_panels, wrapped_panel, write_figure,
};
pub use style::{Format, PlotResult, color};
