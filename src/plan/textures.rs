//! What the scene's textures are sampled with: each one's sampler under `--filter`.

use crate::scene::texture::Filter;
use crate::scene::SamplerDesc;
use crate::settings::FilterOverride;

/// The sampler of a texture whose file asks for `file`, under `--filter` (which keeps the
/// file's wrap modes).
pub fn sampler_of(filter: Option<FilterOverride>, file: SamplerDesc) -> SamplerDesc {
    let Some(filter) = filter else { return file };
    let (texel, mipmap) = match filter {
        // The notes' point sampling and bilinear filtering read the base level only.
        FilterOverride::Nearest => (Filter::Nearest, None),
        FilterOverride::Bilinear => (Filter::Linear, None),
        // EWA fetches texels itself; the sampler only has to allow every level.
        FilterOverride::Ewa => (Filter::Nearest, Some(Filter::Nearest)),
        _ => (Filter::Linear, Some(Filter::Linear)),
    };
    SamplerDesc { mag: texel, min: texel, mipmap, max_anisotropy: filter.anisotropy(), ..file }
}
