#!/usr/bin/env node
// Serves the viewer locally: this directory at /, and optionally a directory of trajectory files
// at /data/. Only on 127.0.0.1 unless --host says otherwise; only GET and HEAD; no file outside
// the two directories.
//
//   node viewer/serve.mjs [--port 8000] [--host 127.0.0.1] [DIR]
//   then open http://127.0.0.1:8000/?file=data/pouring.json   (DIR/pouring.json)

import {createReadStream, promises as fs} from 'node:fs';
import {createServer} from 'node:http';
import path from 'node:path';
import {fileURLToPath} from 'node:url';

const TYPES = {
  '.html': 'text/html; charset=utf-8',
  '.js': 'text/javascript; charset=utf-8',
  '.mjs': 'text/javascript; charset=utf-8',
  '.css': 'text/css; charset=utf-8',
  '.json': 'application/json',
  '.urdf': 'application/xml',
  '.xml': 'application/xml',
  '.png': 'image/png',
  '.stl': 'model/stl',
  '.dae': 'model/vnd.collada+xml',
  '.map': 'application/json',
};

export const VIEWER_DIR = path.dirname(fileURLToPath(import.meta.url));

/// Starts the server; `port` 0 takes a free one. Resolves to {server, url}.
export function startServer({port = 8000, host = '127.0.0.1', dataDir = null} = {}) {
  const mounts = [['/data/', dataDir], ['/', VIEWER_DIR]].filter(([, dir]) => dir);
  const server = createServer(async (request, response) => {
    const fail = (code, text) => {
      response.writeHead(code, {'content-type': 'text/plain; charset=utf-8'});
      response.end(`${text}\n`);
    };
    if (request.method !== 'GET' && request.method !== 'HEAD') return fail(405, 'method not allowed');
    let pathname;
    try {
      pathname = decodeURIComponent(new URL(request.url, 'http://localhost').pathname);
    } catch {
      return fail(400, 'bad request');
    }
    const mount = mounts.find(([prefix]) => pathname.startsWith(prefix));
    if (!mount) return fail(404, 'not found');
    const [prefix, dir] = mount;
    const root = path.resolve(dir);
    let file = path.resolve(root, `.${path.sep}${pathname.slice(prefix.length)}`);
    if (file !== root && !file.startsWith(root + path.sep)) return fail(403, 'forbidden');
    try {
      let info = await fs.stat(file);
      if (info.isDirectory()) {
        file = path.join(file, 'index.html');
        info = await fs.stat(file);
      }
      response.writeHead(200, {
        'content-type': TYPES[path.extname(file).toLowerCase()] || 'application/octet-stream',
        'content-length': info.size,
        'cache-control': 'no-cache',
      });
      if (request.method === 'HEAD') return response.end();
      createReadStream(file).pipe(response);
    } catch {
      fail(404, 'not found');
    }
  });
  return new Promise((resolve, reject) => {
    server.once('error', reject);
    server.listen(port, host, () => {
      const address = server.address();
      resolve({server, url: `http://${host}:${address.port}/`});
    });
  });
}

function usage(message) {
  if (message) console.error(`serve: ${message}`);
  console.error('usage: node viewer/serve.mjs [--port N] [--host ADDRESS] [DIR]');
  process.exit(2);
}

if (process.argv[1] && path.resolve(process.argv[1]) === fileURLToPath(import.meta.url)) {
  const options = {port: 8000, host: '127.0.0.1', dataDir: null};
  const args = process.argv.slice(2);
  for (let i = 0; i < args.length; ++i) {
    const a = args[i];
    if (a === '--port') {
      options.port = Number(args[++i]);
      if (!Number.isInteger(options.port) || options.port < 0 || options.port > 65535)
        usage('--port needs a port number');
    } else if (a === '--host') {
      options.host = args[++i];
      if (!options.host) usage('--host needs an address');
    } else if (a === '--help' || a === '-h') {
      usage();
    } else if (a.startsWith('-') || options.dataDir) {
      usage(`unexpected argument '${a}'`);
    } else {
      options.dataDir = a;
    }
  }
  if (options.dataDir) {
    const info = await fs.stat(options.dataDir).catch(() => null);
    if (!info || !info.isDirectory()) usage(`'${options.dataDir}' is not a directory`);
  }
  const {url} = await startServer(options);
  console.log(`serving the viewer at ${url}`);
  if (options.dataDir) console.log(`  ${options.dataDir} at ${url}data/, e.g. ${url}?file=data/pouring.json`);
}
