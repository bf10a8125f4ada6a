//! The debug views: stable lower-case names (the command line's `--view`), what each shows
//! as a picture, and what its raw data (EXR, tests) holds.

/// One way of looking at a frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum DebugView {
    /// The tone-mapped, graded image.
    #[default]
    Final,
    Depth,
    Normals,
    Albedo,
    Specular,
    /// Lighting only: every surface's albedo replaced by white, tone-mapped.
    Lighting,
    PositionError,
    Heatmap,
    Shadow,
    ShadowMap,
    Position,
    /// The final AO term the lighting reads (after blur, upsample and strength).
    Ssao,
    /// AO at its own resolution before the blur.
    SsaoRaw,
    /// The wide sample set's term alone (blurred).
    SsaoWide,
    /// The tight sample set's term alone (blurred).
    SsaoTight,
    /// The brute-force reference AO (slow).
    SsaoReference,
    /// Depth of field: the circle of confusion per pixel, from depth.
    Coc,
    /// The blurred CoC map (quarter size per side): how far blurry regions spread halos.
    CocBlurred,
    /// The blurred depth map (quarter size per side) of the depth-ordering test.
    DepthBlurred,
    /// Which blend of the four DoF levels each pixel uses.
    DofLevels,
    /// The sun's translucent-shadow filter colour at each surface (white = unfiltered).
    TranslucentShadow,
    /// Emitted radiance from the G-buffer (emissive factor x texture x strength).
    Emissive,
    /// The materials' baked ambient occlusion (glTF occlusion texture x strength).
    Occlusion,
    /// Which look volume's shape or blend band each pixel lies in
    /// ([`crate::Renderer::set_volume_shapes`], [`crate::volume_shapes`]).
    Volumes,
}

impl DebugView {
    pub const ALL: [DebugView; 24] = [
        DebugView::Final,
        DebugView::Depth,
        DebugView::Normals,
        DebugView::Albedo,
        DebugView::Specular,
        DebugView::Lighting,
        DebugView::PositionError,
        DebugView::Heatmap,
        DebugView::Shadow,
        DebugView::ShadowMap,
        DebugView::Position,
        DebugView::Ssao,
        DebugView::SsaoRaw,
        DebugView::SsaoWide,
        DebugView::SsaoTight,
        DebugView::SsaoReference,
        DebugView::Coc,
        DebugView::CocBlurred,
        DebugView::DepthBlurred,
        DebugView::DofLevels,
        DebugView::TranslucentShadow,
        DebugView::Emissive,
        DebugView::Occlusion,
        DebugView::Volumes,
    ];

    /// The id the shaders switch on (debug_view.wgsl's VIEW_* constants).
    /// The WGSL constant for this view's id, e.g. `VIEW_SSAO_RAW` (see [`wgsl_view_ids`]).
    pub fn wgsl_name(self) -> String {
        format!("VIEW_{}", self.name().to_uppercase().replace('-', "_"))
    }

    pub fn shader_id(self) -> u32 {
        DebugView::ALL.iter().position(|v| *v == self).unwrap() as u32
    }

    pub fn name(self) -> &'static str {
        match self {
            DebugView::Final => "final",
            DebugView::Depth => "depth",
            DebugView::Normals => "normals",
            DebugView::Albedo => "albedo",
            DebugView::Specular => "specular",
            DebugView::Lighting => "lighting",
            DebugView::PositionError => "position-error",
            DebugView::Heatmap => "heatmap",
            DebugView::Shadow => "shadow",
            DebugView::ShadowMap => "shadow-map",
            DebugView::Position => "position",
            DebugView::Ssao => "ssao",
            DebugView::SsaoRaw => "ssao-raw",
            DebugView::SsaoWide => "ssao-wide",
            DebugView::SsaoTight => "ssao-tight",
            DebugView::SsaoReference => "ssao-reference",
            DebugView::Coc => "coc",
            DebugView::CocBlurred => "coc-blurred",
            DebugView::DepthBlurred => "depth-blurred",
            DebugView::DofLevels => "dof-levels",
            DebugView::TranslucentShadow => "translucent-shadow",
            DebugView::Emissive => "emissive",
            DebugView::Occlusion => "occlusion",
            DebugView::Volumes => "volumes",
        }
    }

    pub fn from_name(name: &str) -> Option<DebugView> {
        DebugView::ALL.iter().copied().find(|v| v.name() == name)
    }

    /// What the picture shows.
    pub fn description(self) -> &'static str {
        match self {
            DebugView::Final => "the tone-mapped, colour-graded image",
            DebugView::Depth => "linear view depth, white near to black far (log scale)",
            DebugView::Normals => "view-space normals as colour (x, y, z mapped to 0..1)",
            DebugView::Albedo => "diffuse albedo from the G-buffer",
            DebugView::Specular => "specular colour from the G-buffer",
            DebugView::Lighting => "lighting only: albedo replaced by white",
            DebugView::PositionError => {
                "position rebuilt from linear depth vs the z-buffer: black exact, red 1 mm, yellow 1 cm"
            }
            DebugView::Heatmap => "light-overlap count: red at or above the budget; legend bottom left",
            DebugView::Shadow => "sun shadow term: white lit, black shadowed",
            DebugView::ShadowMap => "the sun's shadow map depth",
            DebugView::Position => "world position rebuilt from depth (fractional metres as colour)",
            DebugView::Ssao => "ambient occlusion as the lighting applies it: white open, dark occluded",
            DebugView::SsaoRaw => "ambient occlusion before the edge-preserving blur (shows the random-rotation noise)",
            DebugView::SsaoWide => "the wide sample set alone: broad, quasi-GI darkening",
            DebugView::SsaoTight => "the tight sample set alone: contact shadows and edges",
            DebugView::SsaoReference => "brute-force reference AO, hundreds of samples per pixel (slow)",
            DebugView::Coc => {
                "circle of confusion: black sharp, orange blurred behind the focus, blue blurred in front"
            }
            DebugView::CocBlurred => {
                "the blurred CoC map (quarter size): white where a pixel may take a neighbour's halo"
            }
            DebugView::DepthBlurred => {
                "the blurred depth map (quarter size) of the depth-ordering test, white near to black far"
            }
            DebugView::DofLevels => {
                "DoF blend: grey sharp, blue level 1, green level 2, red level 3 (widest); hatched where the pixel takes the blurred CoC"
            }
            DebugView::TranslucentShadow => {
                "light filter colour from shadow-casting transparencies (sun x shadowed spot): white where none is in front"
            }
            DebugView::Emissive => "emitted light from the G-buffer (emissive factor x texture x strength)",
            DebugView::Occlusion => {
                "the materials' baked ambient occlusion (glTF occlusion texture): white open, dark occluded"
            }
            DebugView::Volumes => {
                "look volumes: each volume's colour inside its shape, fainter in its blend band (the later volume wins where they overlap); the lit picture in grey elsewhere"
            }
        }
    }

    /// What an EXR of this view holds.
    pub fn data_description(self) -> &'static str {
        match self {
            DebugView::Final | DebugView::Lighting => {
                "RGB scene-linear HDR radiance (with depth of field) before exposure and tone mapping"
            }
            DebugView::Depth => "linear view depth in metres (all channels)",
            DebugView::Normals => "view-space unit normal xyz (0 on sky)",
            DebugView::Albedo => "linear diffuse albedo RGB",
            DebugView::Specular => "linear specular RGB, gloss in alpha",
            DebugView::PositionError => "R: error in metres, G: error relative to depth",
            DebugView::Heatmap => "exact number of light volumes shading the pixel (all channels)",
            DebugView::Shadow => "sun visibility in [0, 1]",
            DebugView::ShadowMap => "shadow map depth in [0, 1] (light clip space)",
            DebugView::Position => "world-space position xyz in metres (0 on sky)",
            DebugView::Ssao
            | DebugView::SsaoRaw
            | DebugView::SsaoWide
            | DebugView::SsaoTight
            | DebugView::SsaoReference => "AO term in [0, 1], 1 = unoccluded (all channels)",
            DebugView::Coc => {
                "RGB: CoC in [0, 1] (0 with DoF off); A: -1 in the near field (in front of the focus), else 1"
            }
            DebugView::CocBlurred => "blurred CoC in [0, 1] as the composite reads it (all channels; 0 with DoF off)",
            DebugView::DepthBlurred => {
                "blurred depth in metres as the composite reads it (all channels; 0 with DoF off)"
            }
            DebugView::DofLevels => {
                "R: blend position in [0, 3] (0 sharp, 1..3 the blur levels; 3 x the CoC used), G: the CoC used, B: 1 where the pixel is behind its neighbourhood (depth-ordering test), else 0"
            }
            DebugView::TranslucentShadow => {
                "RGB filter colour in [0, 1]: the sun's times the shadowed spot light's at the surface (1 = unfiltered)"
            }
            DebugView::Emissive => "RGB emitted radiance (scene-linear, before exposure)",
            DebugView::Occlusion => "baked occlusion in [0, 1], 1 = unoccluded (all channels; 1 on sky)",
            DebugView::Volumes => {
                "R: index of the volume shown (-1 where none reaches), G: its falloff (1 inside its shape, 1 - d / blend distance in its band), B: how many volumes reach the pixel (falloff > 0); -1, 0, 0 on sky"
            }
        }
    }

    /// Views that read the depth-of-field passes' results (they run only for these).
    pub fn uses_dof(self) -> bool {
        self.is_tonemapped()
            || matches!(self, DebugView::Coc | DebugView::CocBlurred | DebugView::DepthBlurred | DebugView::DofLevels)
    }

    /// Views that are the tone-mapped HDR image rather than a debug visualisation.
    pub fn is_tonemapped(self) -> bool {
        matches!(self, DebugView::Final | DebugView::Lighting)
    }
}

impl std::fmt::Display for DebugView {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// `const VIEW_NAME: u32 = id;` for every view, so the debug-view shader's ids can never
/// drift from [`DebugView::ALL`]; shader.rs puts this in front of every module.
pub fn wgsl_view_ids() -> String {
    DebugView::ALL.iter().map(|v| format!("const {}: u32 = {}u;\n", v.wgsl_name(), v.shader_id())).collect()
}
