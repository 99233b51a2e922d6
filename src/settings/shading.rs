//! The shading frequency, and the debug views that show one quantity instead of the shading.

crate::choice! {
    /// `--shading`: the shading frequencies of the lecture notes.
    pub enum Shading for "--shading", default Phong {
        /// One face normal per triangle; lit once per triangle.
        Flat = "flat",
        /// Lit per vertex, colour interpolated.
        Gouraud = "gouraud",
        /// Normal interpolated, lit per pixel.
        Phong = "phong",
    }

    /// `--debug`: shows one quantity instead of the shading.
    pub enum DebugView for "--debug", default None {
        None = "none",
        /// The mip level D = log2 L of the base-colour texture, as a colour ramp (0 blue .. 8 red).
        MipLevel = "mip-level",
        /// TEXCOORD_0 as red and green (fractional part).
        Uv = "uv",
        /// The shading normal after the normal or height map (Phong shading; the interpolated
        /// normal otherwise), n * 0.5 + 0.5.
        Normals = "normals",
        /// The interpolated normal before any map, n * 0.5 + 0.5.
        NormalsGeometric = "normals-geometric",
        /// Each triangle's barycentric coordinates as RGB.
        Barycentric = "barycentric",
        /// The shadow factor of one light (`--light N`, default the first that casts shadows):
        /// 1 fully lit, 0 fully shadowed, in all three channels.
        ShadowFactor = "shadow-factor",
        /// The shadow map of one light (`--light N` as above) instead of the frame: its depth,
        /// nearer brighter, normalised over the covered texels (black where nothing was drawn);
        /// a point light's six cube faces as a 3x2 grid (+X -X +Y / -Y +Z -Z).
        ShadowMap = "shadow-map",
        /// The environment's cube map (level 0) instead of the frame, unfolded as a cross: +Y
        /// on top, -X +Z +X -Z across the middle, -Y below.
        Env = "env",
        /// One octave of raw improved noise n(p) at p = the object-space point times the solid
        /// material's scale, unscaled (-1..1), in all three channels (0 without a solid texture).
        Noise = "noise",
        /// How many fragments the scene's draws rasterize in each pixel, depth test off, as a
        /// heat map (0 black, 1 blue, 2 cyan, 4 green, 8 yellow, 16 red, 32 and more white);
        /// an EXR keeps the count in alpha.
        Overdraw = "overdraw",
    }
}
