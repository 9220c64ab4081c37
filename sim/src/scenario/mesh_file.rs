//! Triangle meshes read from OBJ, STL and PLY files, in the file's own frame and units:
//! parsed into a plain vertex and triangle list first (and the OBJ's named groups), checked
//! second (finite, indices in range, not empty). The format is the file name's extension.

use std::io::BufReader;
use std::path::{Path, PathBuf};

use ply_rs_bw::ply::{DefaultElement, Property};

/// A mesh as its file gives it: vertices in the file's frame, triangles as vertex indices,
/// and named sets of triangles (an OBJ's `g` and `o` groups; none for STL and PLY).
#[derive(Debug, Clone, PartialEq)]
pub struct MeshFile {
    /// Vertex positions in the file's frame and units.
    pub vertices: Vec<[f64; 3]>,
    /// Triangles, counter-clockwise seen from outside (as exporters write them).
    pub triangles: Vec<[u32; 3]>,
    /// Named groups: each a name and the indices of its triangles, in file order.
    pub groups: Vec<(String, Vec<u32>)>,
}

/// What can be wrong with a scene file (a mesh or a height map image).
#[derive(Debug, thiserror::Error)]
pub enum SceneFileError {
    /// The file could not be opened or read.
    #[error(
        "cannot read '{}' (a path relative to the scenario's folder)",
        path.display()
    )]
    Io {
        /// The resolved path.
        path: PathBuf,
        /// The underlying error.
        #[source]
        err: std::io::Error,
    },
    /// The extension names no format the twin reads.
    #[error("'{}': unknown mesh format '{extension}'; use .obj, .stl or .ply", path.display())]
    UnknownFormat {
        /// The resolved path.
        path: PathBuf,
        /// The extension found (empty for none).
        extension: String,
    },
    /// The file is not valid in its format.
    #[error("'{}' is not a valid {format} file: {message}", path.display())]
    Parse {
        /// The resolved path.
        path: PathBuf,
        /// OBJ, STL, PLY or PNG.
        format: &'static str,
        /// The parser's message.
        message: String,
    },
    /// The file parsed but holds nothing usable, or values the twin cannot use.
    #[error("'{}': {detail}", path.display())]
    Content {
        /// The resolved path.
        path: PathBuf,
        /// What is wrong, with the numbers.
        detail: String,
    },
}

/// A binary STL's 80-byte header and triangle count, and each triangle's bytes.
const STL_HEADER_BYTES: u64 = 84;
const STL_TRIANGLE_BYTES: u64 = 50;

/// Refuses a binary STL whose header counts more or fewer triangles than the file holds
/// (a truncated file); an ASCII one (opening with `solid`) is left to the reader. The
/// reader is left at the start.
fn check_binary_stl_length(
    reader: &mut (impl std::io::Read + std::io::Seek),
) -> Result<(), String> {
    use std::io::SeekFrom;
    let length = reader
        .seek(SeekFrom::End(0))
        .map_err(|err| err.to_string())?;
    reader
        .seek(SeekFrom::Start(0))
        .map_err(|err| err.to_string())?;
    let mut header = [0_u8; STL_HEADER_BYTES as usize];
    let read = reader.read(&mut header).map_err(|err| err.to_string());
    reader
        .seek(SeekFrom::Start(0))
        .map_err(|err| err.to_string())?;
    let read = read?;
    let ascii = header[..read].trim_ascii_start().starts_with(b"solid");
    if ascii {
        return Ok(());
    }
    if (read as u64) < STL_HEADER_BYTES {
        return Err(format!(
            "a binary STL opens with an 84-byte header, the file has {length} bytes"
        ));
    }
    let count = u32::from_le_bytes([header[80], header[81], header[82], header[83]]);
    let needed = STL_HEADER_BYTES + STL_TRIANGLE_BYTES * u64::from(count);
    if needed != length {
        return Err(format!(
            "the binary STL's header counts {count} triangles ({needed} bytes), the file has \
             {length} bytes"
        ));
    }
    Ok(())
}

impl MeshFile {
    /// Reads the mesh at `path`, by its extension (`obj`, `stl`, `ply`, any case).
    pub fn read_file(path: &Path) -> Result<Self, SceneFileError> {
        let extension = path
            .extension()
            .and_then(|e| e.to_str())
            .unwrap_or("")
            .to_ascii_lowercase();
        let io = |err| SceneFileError::Io {
            path: path.to_owned(),
            err,
        };
        let parse = |format, message: String| SceneFileError::Parse {
            path: path.to_owned(),
            format,
            message,
        };
        if !["obj", "stl", "ply"].contains(&extension.as_str()) {
            return Err(SceneFileError::UnknownFormat {
                path: path.to_owned(),
                extension,
            });
        }
        let mut reader = BufReader::new(std::fs::File::open(path).map_err(io)?);
        let mesh = match extension.as_str() {
            "obj" => Self::from_obj(&mut reader).map_err(|m| parse("OBJ", m))?,
            "stl" => Self::from_stl(&mut reader).map_err(|m| parse("STL", m))?,
            _ => Self::from_ply(&mut reader).map_err(|m| parse("PLY", m))?,
        };
        mesh.check().map_err(|detail| SceneFileError::Content {
            path: path.to_owned(),
            detail,
        })?;
        Ok(mesh)
    }

    /// An OBJ's faces (triangulated as fans), each `g` or `o` a named group; materials are
    /// not read.
    pub fn from_obj(reader: &mut impl std::io::BufRead) -> Result<Self, String> {
        let options = tobj::LoadOptions {
            single_index: true,
            triangulate: true,
            ignore_points: true,
            ignore_lines: true,
        };
        let (models, _materials) =
            tobj::load_obj_buf(reader, &options, |_| Err(tobj::LoadError::OpenFileFailed))
                .map_err(|err| err.to_string())?;
        let mut mesh = Self::empty();
        for model in models {
            let offset = mesh.vertices.len() as u32;
            mesh.vertices.extend(
                model
                    .mesh
                    .positions
                    .chunks_exact(3)
                    .map(|p| [p[0], p[1], p[2]]),
            );
            let first = mesh.triangles.len() as u32;
            mesh.triangles.extend(
                model
                    .mesh
                    .indices
                    .chunks_exact(3)
                    .map(|t| [t[0] + offset, t[1] + offset, t[2] + offset]),
            );
            let added = first..mesh.triangles.len() as u32;
            // tobj names faces before any `g` or `o` "unnamed_object": not a group.
            if model.name.is_empty() || model.name == "unnamed_object" || added.is_empty() {
                continue;
            }
            match mesh.groups.iter_mut().find(|(name, _)| *name == model.name) {
                Some((_, triangles)) => triangles.extend(added),
                None => mesh.groups.push((model.name, added.collect())),
            }
        }
        Ok(mesh)
    }

    /// An STL's triangles, ASCII or binary, with coincident corners merged. A binary file
    /// (one that does not open with `solid`) must hold the 50 bytes of each triangle its
    /// header counts.
    pub fn from_stl(reader: &mut (impl std::io::Read + std::io::Seek)) -> Result<Self, String> {
        check_binary_stl_length(reader)?;
        let stl = stl_io::read_stl(reader).map_err(|err| err.to_string())?;
        let index = |i: usize| u32::try_from(i).map_err(|_| format!("vertex index {i} too large"));
        let triangles = stl
            .faces
            .iter()
            .map(|f| {
                Ok([
                    index(f.vertices[0])?,
                    index(f.vertices[1])?,
                    index(f.vertices[2])?,
                ])
            })
            .collect::<Result<_, String>>()?;
        Ok(Self {
            vertices: stl.vertices.iter().map(|v| v.0.map(f64::from)).collect(),
            triangles,
            groups: Vec::new(),
        })
    }

    /// A PLY's `vertex` elements (`x`, `y`, `z`) and `face` elements (`vertex_indices` or
    /// `vertex_index`, polygons triangulated as fans), ASCII or binary.
    pub fn from_ply(reader: &mut impl std::io::Read) -> Result<Self, String> {
        let mut bytes = Vec::new();
        reader
            .read_to_end(&mut bytes)
            .map_err(|err| err.to_string())?;
        let mut cursor = std::io::Cursor::new(bytes.as_slice());
        let parser = ply_rs_bw::parser::Parser::<DefaultElement>::new();
        let header = parser
            .read_header(&mut cursor)
            .map_err(|err| err.to_string())?;
        let body_start = usize::try_from(cursor.position()).unwrap_or(bytes.len());
        super::ply_limits::check_body(&header, &bytes[body_start.min(bytes.len())..])?;
        let payload = parser
            .read_payload(&mut cursor, &header)
            .map_err(|err| err.to_string())?;
        let ply = ply_rs_bw::ply::Ply { header, payload };
        let vertices = ply
            .payload
            .get("vertex")
            .ok_or("no 'vertex' element")?
            .iter()
            .enumerate()
            .map(|(i, vertex)| {
                let coordinate = |name: &str| {
                    vertex
                        .get(name)
                        .and_then(scalar)
                        .ok_or_else(|| format!("vertex {i} has no number '{name}'"))
                };
                Ok([coordinate("x")?, coordinate("y")?, coordinate("z")?])
            })
            .collect::<Result<Vec<_>, String>>()?;
        let mut triangles = Vec::new();
        for (i, face) in ply.payload.get("face").into_iter().flatten().enumerate() {
            let corners = face
                .get("vertex_indices")
                .or_else(|| face.get("vertex_index"))
                .and_then(index_list)
                .ok_or_else(|| format!("face {i} has no list 'vertex_indices'"))?;
            for k in 1..corners.len().saturating_sub(1) {
                triangles.push([corners[0], corners[k], corners[k + 1]]);
            }
        }
        Ok(Self {
            vertices,
            triangles,
            groups: Vec::new(),
        })
    }

    fn empty() -> Self {
        Self {
            vertices: Vec::new(),
            triangles: Vec::new(),
            groups: Vec::new(),
        }
    }

    /// `Ok` for a mesh with triangles, finite vertices and indices in range.
    pub fn check(&self) -> Result<(), String> {
        if self.triangles.is_empty() {
            return Err(
                "no triangles: an empty mesh (faces are `f` lines in OBJ, facets in STL, \
                        `face` elements in PLY)"
                    .to_owned(),
            );
        }
        if let Some((i, v)) = self
            .vertices
            .iter()
            .enumerate()
            .find(|(_, v)| !v.iter().all(|c| c.is_finite()))
        {
            return Err(format!("vertex {i} is {v:?}: coordinates must be finite"));
        }
        let count = self.vertices.len();
        if let Some((i, t)) = self
            .triangles
            .iter()
            .enumerate()
            .find(|(_, t)| t.iter().any(|&k| k as usize >= count))
        {
            return Err(format!(
                "triangle {i} is {t:?}, but there are only {count} vertices"
            ));
        }
        Ok(())
    }
}

fn scalar(property: &Property) -> Option<f64> {
    Some(match *property {
        Property::Float(v) => v as f64,
        Property::Double(v) => v,
        Property::Char(v) => v as f64,
        Property::UChar(v) => v as f64,
        Property::Short(v) => v as f64,
        Property::UShort(v) => v as f64,
        Property::Int(v) => v as f64,
        Property::UInt(v) => v as f64,
        _ => return None,
    })
}

fn index_list(property: &Property) -> Option<Vec<u32>> {
    let signed = |values: Vec<i64>| values.into_iter().map(|v| u32::try_from(v).ok()).collect();
    match property {
        Property::ListUChar(v) => Some(v.iter().map(|&i| i as u32).collect()),
        Property::ListUShort(v) => Some(v.iter().map(|&i| i as u32).collect()),
        Property::ListUInt(v) => Some(v.clone()),
        Property::ListChar(v) => signed(v.iter().map(|&i| i as i64).collect()),
        Property::ListShort(v) => signed(v.iter().map(|&i| i as i64).collect()),
        Property::ListInt(v) => signed(v.iter().map(|&i| i as i64).collect()),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::Cursor;

    const TWO_GROUPS_OBJ: &str = "\
v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\n\
g floor\nf 1 2 3 4\n\
g wall\nf 1 5 6\nf 1 6 2\n";

    #[test]
    fn an_obj_gives_its_groups_by_name() {
        let mesh = MeshFile::from_obj(&mut Cursor::new(TWO_GROUPS_OBJ)).expect("parses");
        mesh.check().expect("valid");
        assert_eq!(mesh.triangles.len(), 4, "{mesh:?}");
        let names: Vec<&str> = mesh.groups.iter().map(|(n, _)| n.as_str()).collect();
        assert_eq!(names, ["floor", "wall"]);
        assert_eq!(mesh.groups[0].1, [0, 1]);
        assert_eq!(mesh.groups[1].1, [2, 3]);
    }

    #[test]
    fn an_ascii_stl_and_an_ascii_ply_give_the_same_triangle() {
        let stl = "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n\
                   vertex 0 1 0\nendloop\nendfacet\nendsolid t\n";
        let ply = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n\
                   property float y\nproperty float z\nelement face 1\n\
                   property list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n\
                   3 0 1 2\n";
        let from_stl = MeshFile::from_stl(&mut Cursor::new(stl)).expect("stl");
        let from_ply = MeshFile::from_ply(&mut Cursor::new(ply)).expect("ply");
        assert_eq!(from_ply.triangles, [[0, 1, 2]]);
        let corners = |m: &MeshFile| m.triangles[0].map(|i| m.vertices[i as usize]);
        assert_eq!(corners(&from_stl), corners(&from_ply));
    }

    #[test]
    fn counts_a_ply_cannot_hold_are_refused_before_anything_is_allocated() {
        let ascii = |body: &str, faces: &str| {
            format!(
                "ply\nformat ascii 1.0\nelement vertex {body}\nproperty float x\n\
                 property float y\nproperty float z\nelement face {faces}\n\
                 property list uchar uint vertex_indices\nend_header\n"
            )
        };
        let binary = |vertices: u32, face: &[u8]| {
            let mut bytes = format!(
                "ply\nformat binary_little_endian 1.0\nelement vertex {vertices}\n\
                 property float x\nproperty float y\nproperty float z\nelement face 1\n\
                 property list uint uint vertex_indices\nend_header\n"
            )
            .into_bytes();
            bytes.extend([0_u8; 36]);
            bytes.extend(face);
            bytes
        };
        let huge_face = [4_000_000_000_u32.to_le_bytes(), [0; 4]].concat();
        let cases: [(Vec<u8>, &str); 5] = [
            (
                (ascii("4000000000", "0") + "0 0 0\n").into_bytes(),
                "element 'vertex' declares 4000000000 elements: the file has 1 lines left",
            ),
            (
                (ascii("3", "1") + "0 0 0\n1 0 0\n0 1 0\n4000000000 0 1 2\n").into_bytes(),
                "'vertex_indices' lists 4000000000 items: the line has 3 values left",
            ),
            (
                binary(4_000_000_000, &[]),
                "element 'vertex' declares 4000000000 elements of at least 12 bytes each",
            ),
            (
                binary(3, &huge_face),
                "'vertex_indices' lists 4000000000 items: more than the 4 bytes left",
            ),
            (
                b"ply\nformat binary_little_endian 1.0\nelement nothing 4000000000\nend_header\n"
                    .to_vec(),
                "element 'nothing' declares 4000000000 elements and no property",
            ),
        ];
        for (file, expected) in cases {
            let message = MeshFile::from_ply(&mut Cursor::new(file)).expect_err(expected);
            assert!(message.contains(expected), "{message}");
        }
        let fine = binary(
            3,
            &[
                [3_u8, 0, 0, 0].as_slice(),
                &[0; 4],
                &1_u32.to_le_bytes(),
                &2_u32.to_le_bytes(),
            ]
            .concat(),
        );
        let mesh = MeshFile::from_ply(&mut Cursor::new(fine)).expect("a whole binary PLY");
        assert_eq!(mesh.triangles, [[0, 1, 2]]);
    }

    #[test]
    fn bad_meshes_say_what_is_wrong() {
        let empty = MeshFile::from_obj(&mut Cursor::new("v 0 0 0\n")).expect("parses");
        assert!(
            empty
                .check()
                .expect_err("an error")
                .contains("no triangles")
        );
        let nan = MeshFile {
            vertices: vec![[0.0, f64::NAN, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
            triangles: vec![[0, 1, 2]],
            groups: Vec::new(),
        };
        assert!(nan.check().expect_err("an error").contains("vertex 0"));
        let out_of_range = MeshFile {
            vertices: vec![[0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
            triangles: vec![[0, 1, 7]],
            groups: Vec::new(),
        };
        assert!(
            out_of_range
                .check()
                .expect_err("an error")
                .contains("only 3 vertices")
        );
        let ply = "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\n0\n";
        let message = MeshFile::from_ply(&mut Cursor::new(ply)).expect_err("an error");
        assert!(message.contains("no number 'y'"), "{message}");
        assert!(MeshFile::from_ply(&mut Cursor::new("not a ply")).is_err());
    }
}
