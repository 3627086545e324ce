// A job's fields by their dotted paths ("vibration.gamma"), as the forms, the server's messages and a
// study's varied fields name them.

export function getPath(source, path) {
  return path.split('.').reduce((node, key) => (node == null ? undefined : node[key]), source);
}

export function setPath(target, path, value) {
  const keys = path.split('.');
  let node = target;
  for (const key of keys.slice(0, -1)) node = node[key] ??= {};
  node[keys[keys.length - 1]] = value;
}

export function deletePath(target, path) {
  const keys = path.split('.');
  const parent = keys.length > 1 ? getPath(target, keys.slice(0, -1).join('.')) : target;
  if (parent && typeof parent === 'object') delete parent[keys[keys.length - 1]];
}
