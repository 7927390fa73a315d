// Starts `salt lsp` for .sl files (the server does all the work).
const vscode = require("vscode");
const { LanguageClient } = require("vscode-languageclient/node");

let client;

function activate(context) {
  const config = vscode.workspace.getConfiguration("salt");
  client = new LanguageClient(
    "salt",
    "Salt",
    { command: config.get("path"), args: ["lsp"] },
    {
      documentSelector: [{ scheme: "file", language: "rsl" }],
      initializationOptions: {
        includeDirs: config.get("includeDirs"),
        defines: config.get("defines"),
      },
    }
  );
  context.subscriptions.push(client);
  client.start();
}

function deactivate() {
  return client ? client.stop() : undefined;
}

module.exports = { activate, deactivate };
