// The parts of three.js the report page uses (report.js), bundled as one classic script that
// defines the global THREE: an inline script under the page's Content-Security-Policy cannot
// import modules. See README.md for the command.
export {
  AmbientLight, Box3, BufferGeometry, Color, ConeGeometry, CylinderGeometry, DirectionalLight, DoubleSide,
  Float32BufferAttribute, Group, Mesh, MeshBasicMaterial, MeshLambertMaterial, PerspectiveCamera, Raycaster,
  Scene, SphereGeometry, TorusGeometry, Vector2, Vector3, WebGLRenderer,
} from "three";
export { OrbitControls } from "three/examples/jsm/controls/OrbitControls.js";
