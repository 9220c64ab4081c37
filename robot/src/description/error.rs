//! What can be wrong with a robot description, each naming where.

/// A URDF that could not be read or that this project cannot use.
///
/// `location` is `file:line` of the offending element when it could be found in the text,
/// else the file alone.
#[derive(Debug, thiserror::Error)]
pub enum DescriptionError {
    /// The file could not be read.
    #[error("{path}: cannot read the robot description")]
    Io {
        /// The path as given.
        path: String,
        /// The underlying error.
        #[source]
        err: std::io::Error,
    },
    /// Not well-formed XML, or not URDF.
    #[error("{source_name}: not a valid URDF: {message}")]
    Parse {
        /// The file or label.
        source_name: String,
        /// The parser's message.
        message: String,
    },
    /// A joint names a link that no `<link>` defines.
    #[error("{location}: joint '{joint}' names {role} link '{link}', which no <link> defines")]
    MissingLink {
        /// `file:line` of the joint.
        location: String,
        /// The joint's name.
        joint: String,
        /// `parent` or `child`.
        role: &'static str,
        /// The undefined link's name.
        link: String,
    },
    /// A revolute joint without a usable `<limit>`.
    #[error(
        "{location}: revolute joint '{joint}' needs <limit lower=.. upper=.. effort=.. velocity=..> \
         with lower < upper and positive effort and velocity; {detail}"
    )]
    MissingLimit {
        /// `file:line` of the joint.
        location: String,
        /// The joint's name.
        joint: String,
        /// What is missing or wrong.
        detail: String,
    },
    /// A joint type the simulator and kinematics do not model.
    #[error(
        "{location}: joint '{joint}' has type '{joint_type}', which crawler-twin does not \
         support (use 'fixed' or 'revolute')"
    )]
    UnsupportedJoint {
        /// `file:line` of the joint.
        location: String,
        /// The joint's name.
        joint: String,
        /// The URDF type attribute.
        joint_type: String,
    },
    /// Some other property of a joint is unusable (a zero axis, for instance).
    #[error("{location}: joint '{joint}': {detail}")]
    InvalidJoint {
        /// `file:line` of the joint.
        location: String,
        /// The joint's name.
        joint: String,
        /// What is wrong.
        detail: String,
    },
    /// A link's inertial or geometry is unusable.
    #[error("{location}: link '{link}': {detail}")]
    InvalidLink {
        /// `file:line` of the link.
        location: String,
        /// The link's name.
        link: String,
        /// What is wrong.
        detail: String,
    },
    /// The links and joints do not form one tree.
    #[error("{source_name}: the links and joints do not form one tree: {detail}")]
    NotATree {
        /// The file or label.
        source_name: String,
        /// What is wrong.
        detail: String,
    },
}
